#pragma once
// The bounded gain law of a CED inverter (SPEC §2, eq. (138)): used by the simulator and by the
// worst-case duty bounds (analysis/duty_bounds.hpp).
#include "cedplan/model/control_configuration.hpp"

namespace cedplan {

// Bounded gain gamma(|P|) of eq. (138) for a line with limit pmax.
[[nodiscard]] double boundedGain(double abs_flow, double pmax, double gamma_max, double epsilon);

// d gamma / d|P| of eq. (138); on the ramp's end points the slope of the interval to the right.
[[nodiscard]] double boundedGainSlope(double abs_flow, double pmax, double gamma_max, double epsilon);

}  // namespace cedplan
