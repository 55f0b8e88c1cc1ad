#pragma once
// A droop control configuration (SPEC §2, §7): which inverters run constraint-enforcing droop,
// with which law, on which lines, with which gain. The design's output (analysis/design.hpp,
// controlFromDesign), the configuration file's content (io/configuration_loader.hpp) and the
// simulator's input (simulation/).
#include <array>
#include <string>
#include <vector>

#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// The gain law of a CED inverter (docs/file-format.md, "Configuration files").
enum class CedLaw {
  SingleLine,   // eqs. (137)-(139): the bounded gain of eq. (138) on one incident line
  AllIncident,  // Chapter 4, eq. (51): an unbounded barrier gain on every incident line
};
template <>
struct EnumNames<CedLaw> {
  static constexpr std::array<EnumName<CedLaw>, 2> entries{
      {{CedLaw::SingleLine, "single_line"}, {CedLaw::AllIncident, "all_incident"}}};
};

// One CED inverter at `bus`. SingleLine: enforces its incident `line` (sigma(bus) = the line's
// other end) with the bounded gain of eq. (138), gamma_max and epsilon. AllIncident: enforces
// every incident line with the barrier gain of eq. (51), epsilon and barrier_c; `line` is not
// used (kept a valid incident line, the first one, so that per-entry reports can name one).
struct CedControl {
  BusIndex bus;
  LineIndex line;
  double gamma_max = 1.0;  // >= 1 (SingleLine)
  double epsilon = 0.2;    // ramp / barrier width, 0 < epsilon < 1
  CedLaw law = CedLaw::SingleLine;
  double barrier_c = 0.1;  // C of eq. (51), > 0 (AllIncident)
};

// Empty = plain droop everywhere. A symmetric placement is two entries on the same line.
struct ControlConfiguration {
  std::vector<CedControl> ced;
};

// The lines entry `ced` enforces: {ced.line} (SingleLine) or every line incident to ced.bus
// (AllIncident), in incidence order. Precondition: the entry's bus is in range.
[[nodiscard]] std::vector<LineIndex> enforcedLines(const Network& network, const CedControl& ced);

// Every problem with `control` on `network` (bus or line out of range, bus not an inverter,
// bus not an end of its line, a bus listed twice, a line enforced twice from the same end,
// gamma_max < 1, epsilon outside (0, 1), C <= 0). Empty when the configuration can be simulated.
[[nodiscard]] std::vector<std::string> controlProblems(const Network& network,
                                                       const ControlConfiguration& control);

}  // namespace cedplan
