#pragma once
// A droop control configuration (SPEC §2, §7): which inverters run constraint-enforcing droop,
// on which line, with which gain bound. The design's output (analysis/design.hpp,
// controlFromDesign), the configuration file's content (io/configuration_loader.hpp) and the
// simulator's input (simulation/).
#include <string>
#include <vector>

#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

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

// Every problem with `control` on `network` (bus or line out of range, bus not an inverter,
// bus not an end of its line, a bus listed twice, gamma_max < 1, epsilon outside (0, 1)).
// Empty when the configuration can be simulated.
[[nodiscard]] std::vector<std::string> controlProblems(const Network& network,
                                                       const ControlConfiguration& control);

}  // namespace cedplan
