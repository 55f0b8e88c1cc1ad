#include "settling_extension.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/slowest_mode.hpp"
#include "cedplan/simulation/tolerances.hpp"

namespace cedplan::detail {

namespace tol = simulation_tolerance;

// A chunk meant to reach the settling check's earliest end is stretched by this fraction, so that
// rounding in t + chunk cannot leave the run a hair short of it.
constexpr double kDeadlineStretch = 1e-9;

SettlingCheck::SettlingCheck(const Network& network, double last_step, std::optional<double> given_rate)
    : network_(&network), last_step_(last_step) {
  if (given_rate) rate_ = given_rate;
}

std::optional<double> SettlingCheck::rate() const {
  if (!rate_) rate_ = fastestSlowestDecayRate(*network_);
  if (*rate_ && !(**rate_ > 0.0)) return std::nullopt;  // no slowest mode
  return *rate_;
}

bool SettlingCheck::lastedLongEnough(double end) const {
  const std::optional<double> r = rate();
  return !r || (end - last_step_) * *r >= tol::kSettleTimeConstants;
}

bool SettlingCheck::lastedLongEnoughAfter(double start, double end) const {
  const std::optional<double> r = rate();
  return !r || (end - std::max(start, last_step_)) * *r >= tol::kSettleTimeConstants;
}

double SettlingCheck::earliestEnd() const {
  const std::optional<double> r = rate();
  return r ? last_step_ + tol::kSettleTimeConstants / *r : last_step_;
}

SettlingExtension::SettlingExtension(const Network& network, const ControlConfiguration& control,
                                     double duration, const SettlingCheck& check)
    : network_(network), control_(control), check_(check) {
  record_.nominal_duration = duration;
  record_.cap = std::max(tol::kExtensionCapFactor * duration, duration + tol::kExtensionCapAllowance);
}

bool SettlingExtension::steadyStateExists(const DroopDynamics& dynamics) {
  if (steady_state_) return *steady_state_;
  const Equilibrium eq = findEquilibrium(network_, control_, dynamics.inputs());
  steady_state_ = eq.converged();
  if (*steady_state_) {
    std::vector<double> state(dynamics.numStates());
    for (std::size_t s = 0; s < state.size(); ++s) state[s] = eq.angles[dynamics.busOf(s).value()];
    steady_rate_ = slowestRate(dynamics, state);
  }
  return *steady_state_;
}

std::optional<double> SettlingExtension::stop(ExtensionOutcome outcome) {
  record_.outcome = outcome;
  return std::nullopt;
}

std::optional<double> SettlingExtension::next(const DroopDynamics& dynamics, const RunMonitor& monitor) {
  const double t = monitor.lastTime();
  const double spread = monitor.lastSpread();
  const double band = monitor.spreadBand();
  const bool extended = record_.chunks > 0;
  if (monitor.slipDetected()) return stop(extended ? ExtensionOutcome::Slipped : ExtensionOutcome::NotNeeded);
  const bool small = spread < band;
  if (small && check_.lastedLongEnough(t))
    return stop(extended ? ExtensionOutcome::Settled : ExtensionOutcome::NotNeeded);

  // Unsettled. A spread above the band is only worth more time if the final inputs have a steady
  // state to settle at (else no time is enough: lost), and, after a chunk, if it is still
  // decreasing (else the run is drifting or oscillating: lost).
  if (!small && !steadyStateExists(dynamics)) return stop(ExtensionOutcome::NoSteadyState);
  if (!small && extended && !(spread < previous_spread_)) return stop(ExtensionOutcome::NotConverging);
  // No end within the cap passes the settling check: no extension can settle the run.
  if (check_.earliestEnd() > record_.cap) return stop(ExtensionOutcome::BeyondCap);
  if (t >= record_.cap) return stop(ExtensionOutcome::CapReached);

  // The chunk: at least what the settling check still needs; above the band, the time the slowest
  // mode at the steady state takes from this spread to a fraction of the band; at least twice the
  // previous chunk, so that a slower approach than predicted needs few chunks.
  double chunk = std::max(0.0, check_.earliestEnd() - t) * (1.0 + kDeadlineStretch);
  if (!small) {
    const std::optional<double> rate = steady_rate_ ? steady_rate_ : check_.rate();
    chunk = std::max(chunk, rate && *rate > 0.0
                                ? std::log(spread / (tol::kExtensionTargetFraction * band)) / *rate
                                : record_.nominal_duration);
  }
  chunk = std::max(chunk, 2.0 * previous_chunk_);
  const double end = std::min(t + chunk, record_.cap);
  if (!(end > t)) return stop(ExtensionOutcome::CapReached);
  previous_spread_ = spread;
  previous_chunk_ = end - t;
  ++record_.chunks;
  return end;
}

}  // namespace cedplan::detail
