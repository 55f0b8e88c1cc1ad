#pragma once
// Scenario inputs against the expected operating range (Definition 5.1, SPEC §3): every
// guarantee assumes P_Ref,k in [pg_min, pg_max] and P0_L,k in [0, pl_max]. A scenario that
// leaves the box is refused by the loader, or, with --allow-outside-range, run and marked.
#include <cstddef>
#include <optional>
#include <vector>

#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

enum class ScenarioInput { Pref, Pload };
template <>
struct EnumNames<ScenarioInput> {
  static constexpr std::array<EnumName<ScenarioInput>, 2> entries{{{ScenarioInput::Pref, "pref"}, {ScenarioInput::Pload, "pload"}}};
};

// Slack of the range test, relative to the bound (at least this many p.u.): a value written at
// a bound, or computed from one in decimal p.u., passes; far below any meaningful power.
inline constexpr double kRangeRelativeTolerance = 1e-9;

struct InputRange {
  double min = 0.0;  // p.u.; -inf for P_Ref at an infinite bus
  double max = 0.0;  // p.u.; +inf for P_Ref at an infinite bus
};

// P_Ref: [pg_min, pg_max] (unbounded at an infinite bus); P0_L: [0, pl_max], at every bus.
[[nodiscard]] InputRange inputRange(const Bus& bus, ScenarioInput input);

// min - tol <= value <= max + tol with tol = kRangeRelativeTolerance * max(1, |bound|).
[[nodiscard]] bool insideRange(double value, InputRange range);

// One input value of a scenario outside its bus's range.
struct OutsideRangeInput {
  std::optional<std::size_t> step;  // index into Scenario::steps; none: the initial inputs
  double at = 0.0;                  // s: 0 for the initial inputs, else the step's time
  ScenarioInput input = ScenarioInput::Pref;
  BusIndex bus;
  double value = 0.0;
  InputRange range;
  bool named = true;  // false: an initial value the scenario does not name (values not named are 0)
};

// Every value the scenario puts in force outside its bus's range: the initial inputs (named
// ones in the scenario's order, then each bus's unnamed 0 that lies outside), then each step's
// named values in order. Skips what checkNetwork reports otherwise: buses that do not exist,
// values that are not finite, buses whose range is malformed (non-finite, pg_min > pg_max,
// pl_max < 0).
[[nodiscard]] std::vector<OutsideRangeInput> inputsOutsideRange(const Network& network,
                                                                const Scenario& scenario);

}  // namespace cedplan
