#pragma once
#include <string>
#include <utility>
#include <vector>

#include "cedplan/model/ids.hpp"

namespace cedplan {

// Set values of P_Ref and P0_L for some buses; buses not named keep their value.
struct InputChange {
  std::vector<std::pair<BusIndex, double>> pref;   // P_Ref,k, p.u.
  std::vector<std::pair<BusIndex, double>> pload;  // P0_L,k, p.u.
};

struct ScenarioStep {
  double at = 0.0;  // s
  InputChange change;
};

// Piecewise-constant inputs over [0, duration]. The system starts in the steady state of the
// initial inputs; a step at t = 0 is a step from that steady state (applied at 0+), like any
// other step, never folded into the initial inputs.
struct Scenario {
  std::string name;
  double duration = 0.0;  // s
  InputChange initial;    // values not named are 0
  std::vector<ScenarioStep> steps;  // sorted by `at`
};

// Full per-bus input vectors at one instant.
struct Injections {
  std::vector<double> pref;   // P_Ref,k per bus (0 at network buses)
  std::vector<double> pload;  // P0_L,k per bus
};

// The initial inputs alone (values not named are 0): the steady state a scenario starts from,
// before any step, also one at t = 0.
[[nodiscard]] Injections initialInputs(const Scenario& scenario, std::size_t num_buses);

// Inputs in force at time t (steps with at <= t applied in order): at t = 0 a step at 0 is in
// force, the inputs of the first piece [0, next step).
[[nodiscard]] Injections inputsAt(const Scenario& scenario, std::size_t num_buses, double t);

}  // namespace cedplan
