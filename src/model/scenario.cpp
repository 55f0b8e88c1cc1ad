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

std::vector<double> givenAngles(const Scenario& scenario, std::size_t num_buses, std::optional<BusIndex> reference) {
  std::vector<double> angles(num_buses, 0.0);
  if (!scenario.state) return angles;
  for (const auto& [bus, value] : scenario.state->angles) angles[bus.value()] = value;
  if (reference) {
    const double shift = angles[reference->value()];
    for (double& a : angles) a -= shift;
  }
  return angles;
}

}  // namespace cedplan
