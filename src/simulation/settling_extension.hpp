#pragma once
// The extension of a run still settling at its nominal end (docs/verification.md, "Durations and
// the extension"): the decisions only — whether to go on, to when, and why it stopped; the
// simulator integrates. The run continues from its final state with its final inputs, in chunks,
// up to a cap, so that no verdict fails for lack of simulated time, while a run that cannot settle
// (no steady state, a slip, a spread that stops decreasing) is judged lost without it.
#include <optional>

#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"
#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/simulation_result.hpp"
#include "run_monitor.hpp"

namespace cedplan::detail {

// The settling check of simulation_tolerance::kSettleTimeConstants: whether a run ending at `end`
// lasted long enough after its last step, at the rate of the network's slowest mode (1/s; none:
// no time scale known, judged on the spread alone).
class SettlingCheck {
 public:
  // The rate given (SimulationOptions::slowest_time_constant), or else fastestSlowestDecayRate of
  // `network`, computed on first use: most runs that slip never need it.
  SettlingCheck(const Network& network, double last_step, std::optional<double> given_rate);

  [[nodiscard]] bool lastedLongEnough(double end) const;
  // The same counted from `start` when that is later than the last step (e.g. the last phase slip).
  [[nodiscard]] bool lastedLongEnoughAfter(double start, double end) const;
  [[nodiscard]] double earliestEnd() const;  // the first end that passes (last_step without a rate)
  [[nodiscard]] std::optional<double> rate() const;

 private:
  const Network* network_;
  double last_step_;
  mutable std::optional<std::optional<double>> rate_;
};

class SettlingExtension {
 public:
  SettlingExtension(const Network& network, const ControlConfiguration& control, double duration,
                    const SettlingCheck& check);

  // At the nominal end and at the end of every chunk, with the dynamics at the final inputs and
  // the monitor at the last point: the time to integrate to next, or nothing once the run can be
  // judged (record().outcome says why).
  [[nodiscard]] std::optional<double> next(const DroopDynamics& dynamics, const RunMonitor& monitor);

  // The nominal duration, the cap, the chunks and the outcome (extended_to is the simulator's: the
  // time the integration reached).
  [[nodiscard]] const RunExtension& record() const { return record_; }

 private:
  // Whether the final inputs have a principal steady state, and the slowest rate there (found once).
  bool steadyStateExists(const DroopDynamics& dynamics);
  [[nodiscard]] std::optional<double> stop(ExtensionOutcome outcome);

  const Network& network_;
  const ControlConfiguration& control_;
  const SettlingCheck& check_;
  RunExtension record_;
  std::optional<bool> steady_state_;
  std::optional<double> steady_rate_;  // 1/s at the steady state (its symmetric part under CED)
  double previous_spread_ = 0.0;
  double previous_chunk_ = 0.0;
};

}  // namespace cedplan::detail
