#pragma once
#include <optional>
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

// A given start (the file's `initial.state`, docs/file-format.md): bus angles instead of the
// steady state of the initial inputs. The model is first order (eq. 7), so the frequencies follow
// from the angles and the inputs; those given are a check the simulator makes at t = 0.
struct InitialState {
  std::vector<std::pair<BusIndex, double>> angles;       // rad; every non-infinite bus (checkNetwork)
  std::vector<std::pair<BusIndex, double>> frequencies;  // Delta omega, rad/s; optional, any buses
};

// Piecewise-constant inputs over [0, duration]. The system starts in the steady state of the
// initial inputs, or at `state` when given; a step at t = 0 is a step from that start (applied
// at 0+), like any other step, never folded into the initial inputs.
struct Scenario {
  std::string name;
  double duration = 0.0;  // s
  InputChange initial;    // values not named are 0
  std::vector<ScenarioStep> steps;  // sorted by `at`
  std::optional<InitialState> state = std::nullopt;  // a given start instead of the steady state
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

// The given start as one angle per bus (rad), shifted so that `reference` (an infinite bus, fixed
// at 0 in the model) is at 0 when the file names it; buses not named are 0. Only differences
// matter to the dynamics. Precondition: scenario.state is set.
[[nodiscard]] std::vector<double> givenAngles(const Scenario& scenario, std::size_t num_buses,
                                              std::optional<BusIndex> reference);

}  // namespace cedplan
