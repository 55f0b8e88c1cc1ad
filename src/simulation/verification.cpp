#include "cedplan/simulation/verification.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "cedplan/analysis/range_points.hpp"
#include "cedplan/model/worker_pool.hpp"
#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/slowest_mode.hpp"

namespace cedplan {

namespace {

// Generated scenarios run this many slowest time constants past their step (e^-12 ~ 6e-6 of the
// initial deviation: well below the synchronization band), within these limits.
constexpr double kSettleTimeConstants = 12.0;
constexpr double kMinGeneratedDuration = 20.0;  // s
constexpr double kMaxGeneratedDuration = 600.0; // s
// A final P_G this far outside [pg_min, pg_max] counts as under-rated (p.u.).
constexpr double kRatingTolerance = 1e-6;

// Long enough for plain droop to settle at the target point (Theorem 3.2's slowest mode there:
// points near the loadability limit settle slowly), unless the user fixed the duration.
// Without a plain-droop steady state at the target (a stress corner droop cannot hold), the
// network's fastest slowest rate (zero angles) still gives the least time it needs, so that the
// run can pass the simulator's settling check (simulation_tolerance::kSettleTimeConstants).
double generatedDuration(const Network& network, const Injections& target, const VerificationOptions& options,
                         std::optional<double> fastest_slowest_rate) {
  if (options.duration) return *options.duration;
  std::optional<double> rate = slowestDecayRate(network, target);
  if (!rate) rate = fastest_slowest_rate;
  const double settle = rate ? kSettleTimeConstants / *rate : kMinGeneratedDuration;
  return options.step_time + std::clamp(settle, kMinGeneratedDuration, kMaxGeneratedDuration);
}

std::vector<LineIndex> violations(const Network& network, const SimulationResult& run, double tolerance) {
  std::vector<LineIndex> out;
  for (std::size_t l = 0; l < run.lines.size(); ++l)
    if (run.lines[l].max_abs_flow > network.line(LineIndex{l}).pmax * (1.0 + tolerance)) out.push_back(LineIndex{l});
  return out;
}

std::vector<LineLoading> lineLoading(const Network& network, const std::vector<ScenarioVerification>& scenarios) {
  std::vector<LineLoading> rows(network.numLines());
  for (std::size_t l = 0; l < rows.size(); ++l) rows[l].line = LineIndex{l};
  const auto take = [&](const SimulationResult& run, std::size_t i, double LineLoading::*loading,
                        std::optional<std::size_t> LineLoading::*scenario) {
    if (run.status != SimulationStatus::Ok) return;
    for (std::size_t l = 0; l < run.lines.size() && l < rows.size(); ++l) {
      const double ratio = run.lines[l].max_abs_flow / network.line(LineIndex{l}).pmax;
      if (!(rows[l].*scenario) || ratio > rows[l].*loading) {
        rows[l].*loading = ratio;
        rows[l].*scenario = i;
      }
    }
  };
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    if (scenarios[i].outsideRange()) continue;
    if (scenarios[i].ced_ran) take(scenarios[i].ced, i, &LineLoading::ced_max_loading, &LineLoading::ced_scenario);
    take(scenarios[i].droop, i, &LineLoading::droop_max_loading, &LineLoading::droop_scenario);
  }
  return rows;
}

std::vector<std::size_t> underRated(const Network& network, const ControlConfiguration& control,
                                    const SimulationResult& run) {
  std::vector<std::size_t> out;
  if (run.status != SimulationStatus::Ok) return out;
  for (std::size_t i = 0; i < control.ced.size(); ++i) {
    const Bus& bus = network.bus(control.ced[i].bus);
    const double pg = run.buses[control.ced[i].bus.value()].final_pg;
    if (pg > bus.pg_max + kRatingTolerance || pg < bus.pg_min - kRatingTolerance) out.push_back(i);
  }
  return out;
}

// Adds one verified scenario to the counts of Verification (scenarios outside the range only to
// `outside_range`).
void count(const Network& network, const VerificationOptions& options, const ScenarioVerification& v,
           Verification& out) {
  if (v.outsideRange()) {
    ++out.outside_range;
    return;
  }
  if (v.ced_ran && !v.cedHolds()) ++out.ced_failures;
  if (!v.under_rated.empty()) ++out.rating_failures;
  const bool droop_ran = v.droop.status == SimulationStatus::Ok ||
                         v.droop.status == SimulationStatus::NoInitialEquilibrium;
  if (!droop_ran) ++out.droop_failures;
  const bool droop_inconclusive = v.droop.synchronization == Synchronization::Inconclusive;
  if (droop_ran && droop_inconclusive) ++out.droop_inconclusive;
  if (droop_ran && !droop_inconclusive && !v.droop.synchronized) ++out.droop_losses;
  if (droop_ran && v.droop.synchronized && !violations(network, v.droop, options.flow_tolerance).empty())
    ++out.droop_overloads;
  if (v.prediction.exact && droop_ran && !droop_inconclusive &&
      v.prediction.equilibrium_excluded == v.droop.synchronized)
    ++out.prediction_mismatches;
}

Verification verifyScenarios(const Network& network, const ControlConfiguration* control,
                             const VerificationOptions& options, VerificationPoints points);

}  // namespace

std::vector<OptionProblem> verificationOptionProblems(const VerificationOptions& options) {
  std::vector<OptionProblem> problems = optionProblems(options);
  if (options.duration && std::isfinite(options.step_time) && !(*options.duration > options.step_time))
    problems.push_back({"duration", optionValueText(*options.duration),
                        "duration > step_time = " + optionValueText(options.step_time)});
  return problems;
}

bool ScenarioVerification::cedHolds() const {
  return ced_ran && ced.status == SimulationStatus::Ok && ced.synchronized && ced_violations.empty();
}

// Theorem 3.1 (SPEC §4) at each piece of the scenario
DroopPrediction predictDroop(const Network& network, const Scenario& scenario) {
  DroopPrediction prediction;
  // A given start (initial.state) may slip on its way to an equilibrium that exists: the cut check
  // predicts the outcome only from a steady state.
  prediction.exact = network.isRadial() && network.isLossless() && !scenario.state;
  const ScenarioCutCheck cuts = checkScenarioCuts(network, scenario);
  const PieceCutCheck& worst = cuts.pieces[cuts.worst];
  prediction.equilibrium_excluded = cuts.equilibriumExcluded();
  prediction.loadability = worst.check.loadability;
  prediction.at = worst.at;
  prediction.critical_cut = worst.check.critical_cut;
  return prediction;
}

VerificationPoints verificationPoints(const Network& network, const VerificationOptions& options) {
  VerificationPoints out;
  if (options.stress) {
    StressPoints stress = lineStressPoints(network, options.progress);
    out.stress = std::move(stress.points);
    out.problems = std::move(stress.problems);
  }
  out.samples = randomRangePoints(network, options.samples, options.seed);
  if (out.samples.size() < options.samples)
    out.problems.push_back("the range admits no balanced random point: fewer samples than asked");
  return out;
}

Verification verifyConfiguration(const Network& network, const ControlConfiguration& control,
                                 const VerificationOptions& options) {
  return verifyConfiguration(network, control, options, verificationPoints(network, options));
}

Verification verifyConfiguration(const Network& network, const ControlConfiguration& control,
                                 const VerificationOptions& options, VerificationPoints points) {
  return verifyScenarios(network, &control, options, std::move(points));
}

Verification verifyDroopOnly(const Network& network, const VerificationOptions& options, VerificationPoints points) {
  return verifyScenarios(network, nullptr, options, std::move(points));
}

namespace {

Verification verifyScenarios(const Network& network, const ControlConfiguration* control,
                             const VerificationOptions& options, VerificationPoints points) {
  Verification out;
  out.droop_only = control == nullptr;
  // The file's scenarios, then one step scenario per generated point, made when its turn comes
  // (its duration needs a steady state and its slowest mode: work that a stop must also cut).
  struct Planned {
    const Scenario* file = nullptr;
    const RangePoint* point = nullptr;
    ScenarioOrigin origin = ScenarioOrigin::File;
  };
  std::vector<Planned> scenarios;
  for (const Scenario& s : network.scenarios()) scenarios.push_back({&s, nullptr, ScenarioOrigin::File});
  for (const RangePoint& p : points.stress) scenarios.push_back({nullptr, &p, ScenarioOrigin::Stress});
  for (const RangePoint& p : points.samples) scenarios.push_back({nullptr, &p, ScenarioOrigin::Sample});
  const Injections mid = midRangePoint(network);
  // The network's time scale, once: generated durations and the settling check of every run.
  const std::optional<double> fastest_slowest_rate = fastestSlowestDecayRate(network);
  const auto scenarioOf = [&](const Planned& planned) {
    if (planned.file != nullptr) return *planned.file;
    const RangePoint& p = *planned.point;
    const double duration = generatedDuration(network, p.inputs, options, fastest_slowest_rate);
    return stepScenario(p.name, mid, p.inputs, options.step_time, duration);
  };
  out.problems = points.problems;

  const ControlConfiguration droop;
  // The settling check's time scale, once for the network (every run of the job shares it).
  SimulationOptions simulation = options.simulation;
  simulation.progress = options.progress;
  if (!simulation.slowest_time_constant && fastest_slowest_rate && *fastest_slowest_rate > 0.0)
    simulation.slowest_time_constant = 1.0 / *fastest_slowest_rate;
  // One scenario under both controls; nothing when a stop request came first or cut a run short
  // (a run cut short proves nothing: the scenario is not counted). Reads only shared constants,
  // so the workers below run it concurrently, each simulation with its own integrator.
  const auto verifyOne = [&](const Planned& planned) -> std::optional<ScenarioVerification> {
    if (options.progress.stopRequested()) return std::nullopt;
    Scenario scenario = scenarioOf(planned);
    ScenarioVerification v;
    v.origin = planned.origin;
    v.ced_ran = control != nullptr;
    if (v.ced_ran) v.ced = simulate(network, *control, scenario, simulation);
    v.droop = simulate(network, droop, scenario, simulation);
    if (v.ced.status == SimulationStatus::Stopped || v.droop.status == SimulationStatus::Stopped) return std::nullopt;
    v.prediction = predictDroop(network, scenario);
    if (v.ced_ran) {
      v.ced_violations = violations(network, v.ced, options.flow_tolerance);
      v.under_rated = underRated(network, *control, v.ced);
    }
    if (planned.origin == ScenarioOrigin::File) v.outside_range = inputsOutsideRange(network, scenario);
    v.scenario = std::move(scenario);
    return v;
  };
  out.planned = scenarios.size();
  options.progress.advance(ProgressStage::Verification, 0, out.planned);
  // Workers take scenario indices in increasing order and store each result at its index, so the
  // result (and every byte of the report) is the same for any number of workers.
  std::vector<std::optional<ScenarioVerification>> results(scenarios.size());
  std::mutex progress_mutex;  // done counts reported in increasing order
  std::size_t done = 0;
  WorkerPool pool(std::clamp<std::size_t>(options.jobs, 1, std::max<std::size_t>(scenarios.size(), 1)));
  pool.run(scenarios.size(), [&](std::size_t i, std::size_t) {
    results[i] = verifyOne(scenarios[i]);
    if (!results[i]) return;
    const std::lock_guard lock(progress_mutex);
    options.progress.advance(ProgressStage::Verification, ++done, out.planned);
  });
  // Stopped: the scenarios verified are those before the first one not finished (a prefix, as
  // sequentially; the ones finished after it are dropped).
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i]) {
      out.interrupted = true;
      break;
    }
    ScenarioVerification& v = *results[i];
    if (scenarios[i].file == nullptr) out.generated_duration = std::max(out.generated_duration, v.scenario.duration);
    out.extended_runs += (v.ced.extension.extended_to ? 1 : 0) + (v.droop.extension.extended_to ? 1 : 0);
    count(network, options, v, out);
    out.scenarios.push_back(std::move(v));
  }
  out.line_loading = lineLoading(network, out.scenarios);
  return out;
}

}  // namespace

}  // namespace cedplan
