#include "cedplan/model/scenario.hpp"

namespace cedplan {

namespace {
void apply(const InputChange& change, Injections& inputs) {
  for (const auto& [bus, value] : change.pref) inputs.pref[bus.value()] = value;
  for (const auto& [bus, value] : change.pload) inputs.pload[bus.value()] = value;
}
}  // namespace

Injections initialInputs(const Scenario& scenario, std::size_t num_buses) {
  Injections inputs{std::vector<double>(num_buses, 0.0), std::vector<double>(num_buses, 0.0)};
  apply(scenario.initial, inputs);
  return inputs;
}

Injections inputsAt(const Scenario& scenario, std::size_t num_buses, double t) {
  Injections inputs = initialInputs(scenario, num_buses);
  for (const ScenarioStep& step : scenario.steps) {
    if (step.at > t) break;
    apply(step.change, inputs);
  }
  return inputs;
}

}  // namespace cedplan
