#pragma once
// The droop control configuration the verification simulator runs (SPEC §2, §7, §9).
#include <string>
#include <vector>

#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

struct Design;

// One CED inverter at `bus`, enforcing its incident `line` (sigma(bus) = the line's other end)
// with the bounded gain of eq. (138).
struct CedControl {
  BusIndex bus;
  LineIndex line;
  double gamma_max = 1.0;  // >= 1
  double epsilon = 0.2;    // ramp width, 0 < epsilon < 1
};

// Empty = plain droop everywhere. A symmetric placement is two entries on the same line.
struct ControlConfiguration {
  std::vector<CedControl> ced;
};

// Bounded gain gamma(|P|) of eq. (138) for a line with limit pmax.
[[nodiscard]] double boundedGain(double abs_flow, double pmax, double gamma_max, double epsilon);

// d gamma / d|P| of eq. (138); on the ramp's end points the slope of the interval to the right.
[[nodiscard]] double boundedGainSlope(double abs_flow, double pmax, double gamma_max, double epsilon);

// The configuration a design deploys: one entry per CED inverter (Definitions 6.6, 6.7).
[[nodiscard]] ControlConfiguration controlFromDesign(const Design& design);

// Every problem with `control` on `network` (bus or line out of range, bus not an inverter,
// bus not an end of its line, a bus listed twice, gamma_max < 1, epsilon outside (0, 1)).
// Empty when the configuration can be simulated.
[[nodiscard]] std::vector<std::string> controlProblems(const Network& network,
                                                       const ControlConfiguration& control);

}  // namespace cedplan
