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

// Piecewise-constant inputs over [0, duration].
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

// Inputs in force at time t (steps with at <= t applied in order).
[[nodiscard]] Injections inputsAt(const Scenario& scenario, std::size_t num_buses, double t);

}  // namespace cedplan
