#include "cedplan/simulation/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/tolerances.hpp"
#include "cedplan/simulation/verification.hpp"
#include "cvode_integrator.hpp"
#include "run_monitor.hpp"
#include "settling_extension.hpp"

namespace cedplan {

namespace {

namespace tol = simulation_tolerance;

std::string joined(const std::vector<std::string>& problems) {
  std::string out;
  for (const std::string& p : problems) out += (out.empty() ? "" : "; ") + p;
  return out;
}

// Times where the inputs change, strictly inside (0, duration), sorted and unique.
std::vector<double> segmentBoundaries(const Scenario& scenario) {
  std::vector<double> times;
  for (const ScenarioStep& step : scenario.steps)
    if (step.at > 0.0 && step.at < scenario.duration) times.push_back(step.at);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  times.push_back(scenario.duration);
  return times;
}

std::string scenarioProblems(const Network& network, const Scenario& scenario) {
  if (!(scenario.duration > 0.0) || !std::isfinite(scenario.duration))
    return "scenario " + scenario.name + ": duration = " + std::to_string(scenario.duration) +
           ". Violated constraint: 0 < duration < inf";
  const auto bad = [&](const InputChange& c) {
    const auto out = [&](const auto& entry) {
      return entry.first.value() >= network.numBuses() || !std::isfinite(entry.second);
    };
    return std::any_of(c.pref.begin(), c.pref.end(), out) || std::any_of(c.pload.begin(), c.pload.end(), out);
  };
  if (bad(scenario.initial) ||
      std::any_of(scenario.steps.begin(), scenario.steps.end(), [&](const ScenarioStep& s) {
        return bad(s.change) || !std::isfinite(s.at);
      }))
    return "scenario " + scenario.name + ": an input names a bus out of range or is not finite";
  if (scenario.state) {
    const auto out = [&](const std::vector<std::pair<BusIndex, double>>& values) {
      return std::any_of(values.begin(), values.end(), [&](const auto& entry) {
        return entry.first.value() >= network.numBuses() || !std::isfinite(entry.second);
      });
    };
    if (out(scenario.state->angles) || out(scenario.state->frequencies))
      return "scenario " + scenario.name + ": the initial state names a bus out of range or is not finite";
  }
  return {};
}

// Why the initial inputs have no equilibrium, with the Theorem 3.1 verdict for plain droop.
std::string noEquilibriumMessage(const Network& network, const ControlConfiguration& control,
                                 const Injections& inputs, const Equilibrium& eq) {
  std::ostringstream msg;
  msg << "no steady state of the initial inputs: " << eq.message;
  if (control.ced.empty()) {
    const CutCheck cuts = checkCuts(network, inputs);
    if (cuts.finite_inputs && cuts.equilibrium_excluded && cuts.critical_cut) {
      msg << "; Theorem 3.1 excludes an equilibrium: cut imbalance " << cuts.critical_cut->imbalance
          << " > capacity " << cuts.critical_cut->capacity;
    }
  }
  return msg.str();
}

// The settling check's time scale: kSettleTimeConstants of the slowest mode after the last step
// (tolerances.hpp). The time constant is the lower bound of fastestSlowestDecayRate: a run shorter
// than that many of it cannot have settled, whatever its state.
detail::SettlingCheck settlingCheck(const Network& network, const Scenario& scenario,
                                    const SimulationOptions& options) {
  const double last_step = scenario.steps.empty() ? 0.0 : scenario.steps.back().at;
  std::optional<double> given;
  if (options.slowest_time_constant) given = 1.0 / *options.slowest_time_constant;
  return {network, last_step, given};
}

// The verdict at the end of the run (its extension included). Synchronized needs the spread below
// the band after long enough a run; a small spread too early, or a spread still converging when
// the extension could go no further, is Inconclusive; anything else (a slip, a failure, a spread
// that has no steady state to settle at or stopped decreasing) is Lost.
void judgeSynchronization(const detail::SettlingCheck& check, SimulationResult& result) {
  const bool ran = result.status == SimulationStatus::Ok && !result.slip.detected;
  const bool small = result.final_frequency_spread < result.spread_band;
  const ExtensionOutcome outcome = result.extension.outcome;
  const bool resettled = result.status == SimulationStatus::Ok && result.slip.detected && small &&
                         check.lastedLongEnoughAfter(result.slip.last_time, result.end_time);
  if (resettled) {
    result.synchronization = Synchronization::Resynchronized;
    result.slip.resynchronized = true;
  } else if (!ran) {
    result.synchronization = Synchronization::Lost;
  } else if (small) {
    result.synchronization = check.lastedLongEnough(result.end_time) ? Synchronization::Synchronized
                                                                     : Synchronization::Inconclusive;
  } else {
    result.synchronization = outcome == ExtensionOutcome::CapReached || outcome == ExtensionOutcome::BeyondCap
                                 ? Synchronization::Inconclusive
                                 : Synchronization::Lost;
  }
  result.synchronized = result.synchronization == Synchronization::Synchronized;
  if (result.synchronization != Synchronization::Lost && result.synchronization != Synchronization::Resynchronized)
    if (const std::optional<double> rate = check.rate()) result.slowest_time_constant = 1.0 / *rate;
}

SimulationResult run(const Network& network, const ControlConfiguration& control, const Scenario& scenario,
                     std::vector<double> initial_state, const SimulationOptions& options,
                     SimulationResult result) {
  DroopDynamics dynamics(network, control);
  detail::RunMonitor monitor(dynamics, control, scenario.duration, options.seriesSamples());
  const detail::SettlingCheck check = settlingCheck(network, scenario, options);
  detail::SettlingExtension extension(network, control, scenario.duration, check);
  std::vector<double> y = std::move(initial_state);
  try {
    detail::CvodeIntegrator integrator(dynamics, options.rtol, options.atol, options.max_steps);
    const detail::StepPolynomialSource polynomial = [&](detail::StepPolynomial& out) {
      integrator.lastStepPolynomial(out);
    };
    double t = 0.0;
    long steps = 0;
    std::optional<double> stopped_at;
    // Internal steps up to t_end (a stop request ends the run; past the duration, so does a slip).
    const auto advance = [&](double t_end, bool until_slip) {
      while (t < t_end) {
        if (++steps > options.max_steps) {
          std::ostringstream msg;
          msg << "stopped at t = " << t << ": more than sim.max_steps = " << options.max_steps << " internal steps";
          throw detail::CvodeFailure(msg.str(), false);
        }
        if (options.progress.stopRequested()) {
          stopped_at = t;
          return;
        }
        t = integrator.step();
        monitor.step(t, integrator.state(), polynomial);
        if (until_slip && monitor.slipDetected()) return;
      }
    };
    try {
      for (const double t_end : segmentBoundaries(scenario)) {
        dynamics.setInputs(inputsAt(scenario, network.numBuses(), t));
        integrator.start(t, y, t_end);
        monitor.beginSegment(t, y);
        advance(t_end, false);
        if (stopped_at) break;
        const std::span<const double> s = integrator.state();
        y.assign(s.begin(), s.end());
      }
      // Still settling at the duration: on from the final state with the final inputs, no restart.
      while (!stopped_at && options.extend) {
        const std::optional<double> next = extension.next(dynamics, monitor);
        if (!next) break;
        monitor.extendTo(*next);
        integrator.extendStop(*next);
        advance(*next, true);
      }
    } catch (const detail::CvodeFailure&) {
      result.stats = integrator.stats();
      throw;
    }
    result.stats = integrator.stats();
    result.status = stopped_at ? SimulationStatus::Stopped : SimulationStatus::Ok;
    if (stopped_at) {
      std::ostringstream msg;
      msg << "stopped at t = " << *stopped_at << " (time limit or interrupt)";
      result.message = msg.str();
    }
  } catch (const detail::CvodeFailure& failure) {
    result.status = failure.nonFinite() ? SimulationStatus::NonFinite : SimulationStatus::IntegratorFailure;
    result.message = failure.what();
  }
  monitor.finish(result);
  result.extension = extension.record();
  if (!options.extend) result.extension.outcome = ExtensionOutcome::Off;
  if (result.extension.chunks > 0) result.extension.extended_to = result.end_time;
  judgeSynchronization(check, result);
  return result;
}

SimulationResult invalid(std::string message) {
  SimulationResult result;
  result.status = SimulationStatus::InvalidInput;
  result.message = std::move(message);
  return result;
}

// Checks shared by both entry points; empty when the run can start.
std::string inputProblems(const Network& network, const ControlConfiguration& control, const Scenario& scenario,
                          const SimulationOptions& options) {
  std::vector<std::string> problems;
  for (const OptionProblem& p : optionProblems(options)) problems.push_back(p.message());
  const std::vector<std::string> control_problems = controlProblems(network, control);
  problems.insert(problems.end(), control_problems.begin(), control_problems.end());
  if (const std::string s = scenarioProblems(network, scenario); !s.empty()) problems.push_back(s);
  return joined(problems);
}

// The frequencies given with the initial state against those eq. (7) gives at the given angles
// under the initial inputs (kInitialFrequencyTolerance); empty when they agree.
std::string frequencyProblems(const Network& network, const ControlConfiguration& control, const Scenario& scenario,
                              std::span<const double> state) {
  DroopDynamics dynamics(network, control);
  dynamics.setInputs(initialInputs(scenario, network.numBuses()));
  std::vector<double> rate(dynamics.numStates());
  dynamics.derivative(state, rate);
  std::ostringstream msg;
  msg.precision(10);
  for (const auto& [bus, given] : scenario.state->frequencies) {
    const std::size_t s = dynamics.stateOf(bus);
    const double implied = s == DroopDynamics::kNoState ? 0.0 : rate[s];
    if (std::abs(given - implied) <= tol::kInitialFrequencyTolerance * std::max(1.0, std::abs(implied))) continue;
    msg << (msg.tellp() > 0 ? "; " : "") << "scenario " << scenario.name << ": initial.state.frequencies."
        << network.bus(bus).id << " = " << given << " rad/s, but the given angles and initial inputs give "
        << implied << " rad/s (eq. 7: the model is first order, its frequencies follow from the angles)";
  }
  return msg.str();
}

// From the scenario's initial.state (its angles, the infinite bus the reference at 0).
SimulationResult simulateFromGiven(const Network& network, const ControlConfiguration& control,
                                   const Scenario& scenario, const SimulationOptions& options) {
  const std::vector<double> angles = givenAngles(scenario, network.numBuses(), network.infiniteBus());
  const DroopDynamics dynamics(network, control);
  std::vector<double> state(dynamics.numStates());
  for (std::size_t s = 0; s < state.size(); ++s) state[s] = angles[dynamics.busOf(s).value()];
  if (const std::string problems = frequencyProblems(network, control, scenario, state); !problems.empty())
    return invalid(problems);
  SimulationResult result;
  result.given_start = true;
  return run(network, control, scenario, std::move(state), options, std::move(result));
}

}  // namespace

SimulationResult simulate(const Network& network, const ControlConfiguration& control, const Scenario& scenario,
                          const SimulationOptions& options) {
  if (const std::string problems = inputProblems(network, control, scenario, options); !problems.empty())
    return invalid(problems);
  if (scenario.state) return simulateFromGiven(network, control, scenario, options);
  // The steady state before any step: a step at t = 0 applies from it, at 0+.
  const Injections initial = initialInputs(scenario, network.numBuses());
  SimulationResult result;
  result.initial_equilibrium = findEquilibrium(network, control, initial);
  if (!result.initial_equilibrium->converged()) {
    result.status = SimulationStatus::NoInitialEquilibrium;
    result.message = noEquilibriumMessage(network, control, initial, *result.initial_equilibrium);
    result.extension.nominal_duration = scenario.duration;  // reported even though nothing ran
    return result;
  }
  const DroopDynamics dynamics(network, control);
  std::vector<double> state(dynamics.numStates());
  for (std::size_t s = 0; s < state.size(); ++s)
    state[s] = result.initial_equilibrium->angles[dynamics.busOf(s).value()];
  return run(network, control, scenario, std::move(state), options, std::move(result));
}

SimulationResult simulateFrom(const Network& network, const ControlConfiguration& control, const Scenario& scenario,
                              std::span<const double> initial_angles, const SimulationOptions& options) {
  std::string problems = inputProblems(network, control, scenario, options);
  if (initial_angles.size() != network.numBuses() ||
      !std::all_of(initial_angles.begin(), initial_angles.end(), [](double a) { return std::isfinite(a); }))
    problems += std::string(problems.empty() ? "" : "; ") + "initial_angles: size " +
                std::to_string(initial_angles.size()) + ". Violated constraint: one finite angle per bus (" +
                std::to_string(network.numBuses()) + ")";
  if (!problems.empty()) return invalid(problems);
  const DroopDynamics dynamics(network, control);
  std::vector<double> state(dynamics.numStates());
  for (std::size_t s = 0; s < state.size(); ++s) state[s] = initial_angles[dynamics.busOf(s).value()];
  return run(network, control, scenario, std::move(state), options, SimulationResult{});
}

}  // namespace cedplan
