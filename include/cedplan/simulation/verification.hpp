#pragma once
// The main job's verification (SPEC §9): every scenario of the file, the per-line stress
// extremes and seeded random points of the range, each simulated under the designed CED
// configuration and under plain droop, with Theorem 3.1's prediction for the droop run.
#include "cedplan/model/enum_names.hpp"
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/analysis/range_points.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/progress.hpp"
#include "cedplan/model/scenario_range.hpp"
#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/simulation/simulation_result.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "cedplan/simulation/slowest_mode.hpp"  // slowestDecayRate, fastestSlowestDecayRate

namespace cedplan {

// Most random points one run verifies (each is two simulations; at ~0.1 s each on a small
// network this is hours already): a bound on the work a typo can ask for (issue 15).
inline constexpr double kMaxVerificationSamples = 100'000;

struct VerificationOptions {
  SimulationOptions simulation;
  bool stress = true;                 // per-line flow extremes of the range (2 per line)
  std::size_t samples = 50;           // seeded random balanced points of the range
  std::uint64_t seed = 1;
  double step_time = 1.0;             // generated scenarios step from mid-range at this time, s
  std::optional<double> duration;     // generated scenarios' length, s (> step_time); default from each target's slowest mode
  double flow_tolerance = 1e-3;       // relative excess of max |P| over pmax counted as a violation
  Progress progress;                  // scenario k of n (stage Verification); a stop request ends
                                      // the run after the current scenarios, marked interrupted
  // Scenarios verified at the same time (worker threads; `run -j`). The result does not depend on
  // it: scenarios are handed out by index and their results stored by index.
  std::size_t jobs = 1;

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    SimulationOptions::forEachOption(self.simulation, visit);
    visit(OptionInfo{"samples", "Random points of the range to verify",
                     OptionRule::closedInterval(0, kMaxVerificationSamples)},
          self.samples);
    visit(OptionInfo{"seed", "Seed of the random points"}, self.seed);
    visit(OptionInfo{"stress", "The per-line stress extremes of the range (on by default)"}, self.stress);
    visit(OptionInfo{"duration", "Length of generated scenarios, s (default: from the slowest mode)",
                     OptionRule::positive()},
          self.duration);
    visit(OptionInfo{"step_time", "Generated scenarios step from mid-range at this time, s", OptionRule::positive(),
                     false},
          self.step_time);
    visit(OptionInfo{"jobs", "Scenarios verified in parallel (results do not depend on it)", OptionRule::atLeast(1),
                     false},
          self.jobs);
    visit(OptionInfo{"flow_tolerance", "Relative excess of max |P| over pmax counted as a violation",
                     OptionRule::halfOpen(0.0, 1.0), false},
          self.flow_tolerance);
  }
};

// optionProblems(options) and the rule between two of them (duration > step_time).
[[nodiscard]] std::vector<OptionProblem> verificationOptionProblems(const VerificationOptions& options);

enum class ScenarioOrigin { File, Stress, Sample };
template <>
struct EnumNames<ScenarioOrigin> {
  static constexpr std::array<EnumName<ScenarioOrigin>, 3> entries{{{ScenarioOrigin::File, "file"}, {ScenarioOrigin::Stress, "stress"}, {ScenarioOrigin::Sample, "sample"}}};
};

// Theorem 3.1 over the pieces of a piecewise-constant scenario.
struct DroopPrediction {
  bool equilibrium_excluded = false;  // in some piece
  double loadability = 0.0;           // least over the pieces
  double at = 0.0;                    // start of the least-loadable piece
  std::optional<CriticalCut> critical_cut;
  bool exact = false;                 // radial: excluded <=> plain droop cannot synchronize
};

struct ScenarioVerification {
  Scenario scenario;
  ScenarioOrigin origin = ScenarioOrigin::File;
  bool ced_ran = true;   // false in a droop-only audit (verifyDroopOnly): `ced` is empty
  SimulationResult ced;
  SimulationResult droop;
  DroopPrediction prediction;
  std::vector<LineIndex> ced_violations;  // lines whose max |P| exceeded pmax (beyond tolerance)
  std::vector<std::size_t> under_rated;   // CED entries whose final P_G left [pg_min, pg_max]
  // A file scenario's inputs outside the expected operating range (loaded with
  // --allow-outside-range): simulated and reported, but outside what the design guarantees, so
  // left out of the counts and the line loading of Verification and of the verdict.
  std::vector<OutsideRangeInput> outside_range;
  [[nodiscard]] bool cedHolds() const;    // ran, ok, synchronized, no violation
  [[nodiscard]] bool outsideRange() const { return !outside_range.empty(); }
};

// One line's worst loading over the verified scenarios, under each control: max over time and
// scenarios of max |P| / pmax (both ends), and the scenario attaining it. Scenarios whose run
// failed (status not ok) are not counted; an unset scenario means none ran.
struct LineLoading {
  LineIndex line;
  double ced_max_loading = 0.0;
  std::optional<std::size_t> ced_scenario;    // index into Verification::scenarios
  double droop_max_loading = 0.0;
  std::optional<std::size_t> droop_scenario;
};

// The counts are over the scenarios inside the range; `outside_range` counts the others.
struct Verification {
  std::vector<ScenarioVerification> scenarios;
  std::vector<LineLoading> line_loading;  // one row per line, in line order (scenarios inside the range)
  std::vector<std::string> problems;      // e.g. stress LPs that failed
  double generated_duration = 0.0;        // longest generated scenario, s
  std::size_t ced_failures = 0;           // scenarios where cedHolds() is false
  std::size_t rating_failures = 0;        // scenarios with an under-rated CED inverter
  std::size_t droop_losses = 0;           // scenarios where plain droop ran and lost synchronization
  // Scenarios where plain droop stayed synchronized but some line exceeded pmax by more than
  // flow_tolerance: the overloads CED exists to prevent.
  std::size_t droop_overloads = 0;
  std::size_t droop_inconclusive = 0;     // ... and had not settled by its end (Synchronization::Inconclusive)
  std::size_t droop_failures = 0;         // scenarios where plain droop could not be simulated
                                          // (integrator failure, non-finite state): not a loss
  std::size_t prediction_mismatches = 0;  // radial: droop outcome differs from Theorem 3.1
  std::size_t extended_runs = 0;          // runs (CED and droop) that went past their duration (RunExtension)
  std::size_t outside_range = 0;          // file scenarios with inputs outside the range (not judged)
  std::size_t planned = 0;                // scenarios to verify; scenarios.size() unless interrupted
  bool interrupted = false;               // stopped by options.progress: `scenarios` is a prefix (the
                                          // scenarios before the first one not finished)
  bool droop_only = false;                // no configuration was verified (verifyDroopOnly)
};

// The generated operating points: per-line stress extremes and seeded random points.
struct VerificationPoints {
  std::vector<RangePoint> stress;
  std::vector<RangePoint> samples;
  std::vector<std::string> problems;
};
[[nodiscard]] VerificationPoints verificationPoints(const Network& network, const VerificationOptions& options);

// Runs every scenario of the file and one step scenario per generated point (from the mid-range
// steady state) under `control` and under plain droop. Never throws for valid input.
[[nodiscard]] Verification verifyConfiguration(const Network& network, const ControlConfiguration& control,
                                               const VerificationOptions& options);
// The same over points already generated (verificationPoints with the same options).
[[nodiscard]] Verification verifyConfiguration(const Network& network, const ControlConfiguration& control,
                                               const VerificationOptions& options, VerificationPoints points);

// The same scenarios under plain droop alone: the audit of a network with no valid design
// (ScenarioVerification::ced_ran false, CED counters 0).
[[nodiscard]] Verification verifyDroopOnly(const Network& network, const VerificationOptions& options,
                                           VerificationPoints points);

// Theorem 3.1 at every piece of the scenario.
[[nodiscard]] DroopPrediction predictDroop(const Network& network, const Scenario& scenario);

}  // namespace cedplan
