#include "cedplan/model/scenario_range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cedplan {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A range the scenario can be judged against (checkNetwork reports the others at the bus).
bool wellFormed(const Bus& bus, ScenarioInput input) {
  if (input == ScenarioInput::Pload) return std::isfinite(bus.pl_max) && bus.pl_max >= 0.0;
  if (bus.kind == BusKind::Infinite) return true;
  return std::isfinite(bus.pg_min) && std::isfinite(bus.pg_max) && bus.pg_min <= bus.pg_max;
}

double slack(double bound) { return kRangeRelativeTolerance * std::max(1.0, std::abs(bound)); }

}  // namespace

InputRange inputRange(const Bus& bus, ScenarioInput input) {
  if (input == ScenarioInput::Pload) return {0.0, bus.pl_max};
  if (bus.kind == BusKind::Infinite) return {-kInfinity, kInfinity};
  return {bus.pg_min, bus.pg_max};
}

bool insideRange(double value, InputRange range) {
  const bool above_min = range.min == -kInfinity || value >= range.min - slack(range.min);
  const bool below_max = range.max == kInfinity || value <= range.max + slack(range.max);
  return above_min && below_max;
}

std::vector<OutsideRangeInput> inputsOutsideRange(const Network& network, const Scenario& scenario) {
  std::vector<OutsideRangeInput> out;
  const auto check = [&](const std::vector<std::pair<BusIndex, double>>& values, ScenarioInput input,
                         std::optional<std::size_t> step, double at) {
    for (const auto& [bus, value] : values) {
      if (bus.value() >= network.numBuses() || !std::isfinite(value)) continue;
      const Bus& b = network.bus(bus);
      if (!wellFormed(b, input)) continue;
      const InputRange range = inputRange(b, input);
      if (!insideRange(value, range)) out.push_back({step, at, input, bus, value, range, true});
    }
  };
  check(scenario.initial.pref, ScenarioInput::Pref, std::nullopt, 0.0);
  check(scenario.initial.pload, ScenarioInput::Pload, std::nullopt, 0.0);
  // The initial values not named are 0, which is outside a range that excludes it (a constant
  // source pg_min = pg_max > 0, an inverter with pg_min > 0).
  for (const ScenarioInput input : {ScenarioInput::Pref, ScenarioInput::Pload}) {
    std::vector<bool> named(network.numBuses(), false);
    for (const auto& [bus, value] :
         input == ScenarioInput::Pref ? scenario.initial.pref : scenario.initial.pload)
      if (bus.value() < named.size()) named[bus.value()] = true;
    for (std::size_t b = 0; b < network.numBuses(); ++b) {
      const Bus& bus = network.bus(BusIndex{b});
      if (named[b] || !wellFormed(bus, input)) continue;
      const InputRange range = inputRange(bus, input);
      if (!insideRange(0.0, range)) out.push_back({std::nullopt, 0.0, input, BusIndex{b}, 0.0, range, false});
    }
  }
  for (std::size_t k = 0; k < scenario.steps.size(); ++k) {
    const ScenarioStep& step = scenario.steps[k];
    check(step.change.pref, ScenarioInput::Pref, k, step.at);
    check(step.change.pload, ScenarioInput::Pload, k, step.at);
  }
  return out;
}

}  // namespace cedplan
