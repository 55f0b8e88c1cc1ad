#pragma once
// The verification simulator of SPEC §9: CVODE BDF with the analytic Jacobian of
// DroopDynamics, restarted at every scenario step; a run still settling at its end is extended
// (SimulationOptions::extend, RunExtension).
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cedplan/model/network.hpp"
#include "cedplan/model/options.hpp"
#include "cedplan/model/progress.hpp"
#include "cedplan/model/scenario.hpp"
#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/simulation/simulation_result.hpp"

namespace cedplan {

// Most samples a time series keeps: each holds every bus's frequency and power and every line's
// flow, so the series of a large network at this count is already hundreds of MB (issue 15).
inline constexpr double kMaxSeriesSamples = 100'000;

struct SimulationOptions {
  double rtol = 1e-8;                // CVODE relative tolerance
  double atol = 1e-10;               // CVODE absolute tolerance on angles, rad
  bool series = false;               // keep a downsampled time series
  std::size_t series_samples = 500;  // samples per series when `series`
  long max_steps = 2'000'000;        // internal steps over the whole run
  // A run still settling at its end goes on from its final state, up to a cap (RunExtension,
  // docs/verification.md); false: judged at the scenario's duration as it stands.
  bool extend = true;
  // The network's slowest time constant for the settling check (s; verification computes it once
  // per network); unset: simulate computes it (fastestSlowestDecayRate, verification.hpp).
  std::optional<double> slowest_time_constant;
  // Looked at every internal step: a stop request (or its deadline) ends the run, status Stopped.
  Progress progress;

  [[nodiscard]] std::size_t seriesSamples() const { return series ? series_samples : 0; }

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    visit(OptionInfo{"rtol", "CVODE relative tolerance", OptionRule::positive()}, self.rtol);
    visit(OptionInfo{"atol", "CVODE absolute tolerance, rad", OptionRule::positive()}, self.atol);
    visit(OptionInfo{"series", "Include downsampled time series (t, dw, P_line, P_G, gamma)"}, self.series);
    visit(OptionInfo{"series_samples", "Samples per series", OptionRule::closedInterval(2, kMaxSeriesSamples)},
          self.series_samples);
    visit(OptionInfo{"max_steps", "CVODE internal steps over the whole run", OptionRule::atLeast(1), false},
          self.max_steps);
    visit(OptionInfo{"extend", "Extend a run still settling at its end, up to a cap (on by default)"}, self.extend);
  }
};

// Simulates `scenario` from the steady state of its initial inputs (initialInputs: a step at
// t = 0 is a step from it), or from its `state` when given (givenAngles; frequencies given there
// that the angles cannot have under `control` are InvalidInput; SimulationResult::given_start).
// Preconditions:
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
