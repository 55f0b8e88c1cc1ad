#pragma once
// The verification simulator of SPEC §9: CVODE BDF with the analytic Jacobian of
// DroopDynamics, restarted at every scenario step.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"
#include "cedplan/simulation/control.hpp"
#include "cedplan/simulation/simulation_result.hpp"

namespace cedplan {

struct SimulationOptions {
  double rtol = 1e-8;             // CVODE relative tolerance, > 0
  double atol = 1e-10;            // CVODE absolute tolerance on angles (rad), > 0
  std::size_t max_samples = 0;    // time-series samples kept (0 = no series; else >= 2)
  long max_steps = 2'000'000;     // internal steps over the whole run, > 0
};

// Every problem with the options, e.g. "sim.rtol = -0.001. Violated constraint: sim.rtol > 0".
[[nodiscard]] std::vector<std::string> simulationOptionProblems(const SimulationOptions& options);

// Simulates `scenario` from the steady state of its initial inputs. Preconditions:
// checkNetwork(network) is empty and the scenario's bus indices are in range. Never throws for
// such input; every failure is a status with a message.
[[nodiscard]] SimulationResult simulate(const Network& network, const ControlConfiguration& control,
                                        const Scenario& scenario, const SimulationOptions& options);

// The same from given bus angles (rad, one per bus; infinite buses' entries are ignored), e.g. a
// steady state of other inputs — "step from a mid-range steady state to a random point".
[[nodiscard]] SimulationResult simulateFrom(const Network& network, const ControlConfiguration& control,
                                            const Scenario& scenario, std::span<const double> initial_angles,
                                            const SimulationOptions& options);

}  // namespace cedplan
