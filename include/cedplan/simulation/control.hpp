#pragma once
// The gain law of a CED inverter the verification simulator runs (SPEC §7, eq. (138)).
#include "cedplan/model/control_configuration.hpp"

namespace cedplan {

// Bounded gain gamma(|P|) of eq. (138) for a line with limit pmax.
[[nodiscard]] double boundedGain(double abs_flow, double pmax, double gamma_max, double epsilon);

// d gamma / d|P| of eq. (138); on the ramp's end points the slope of the interval to the right.
[[nodiscard]] double boundedGainSlope(double abs_flow, double pmax, double gamma_max, double epsilon);

}  // namespace cedplan
