// Issue 11 item 8, "scenario durations adapt": a run still settling at its end goes on from its
// final state (up to max(4 x duration, duration + 600 s)) before it is judged, so that no verdict
// fails for lack of simulated time; a run that cannot settle is judged lost without it.
//
// Most cases use the pair of tests/support (buses a, b; line a-b with B = 3, V = 1), where
// everything is closed-form: with P_a, P_b the net inputs (P_Ref - P0_L) and D = 1/R + D', the
// frequency difference is
//   dw_a - dw_b = (P_a - P)/D_a - (P_b + P)/D_b = (P* - P) (1/D_a + 1/D_b),
//   P* = (P_a/D_a - P_b/D_b) / (1/D_a + 1/D_b)            (the steady flow a -> b),
// a steady state exists iff |P*| < B, and the slowest rate there is B cos(theta*) (1/D_a + 1/D_b)
// with sin(theta*) = P*/B (Theorem 3.2; at zero angles: B (1/D_a + 1/D_b)).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "cedplan/analysis/design.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "cedplan/simulation/tolerances.hpp"
#include "cedplan/simulation/verification.hpp"
#include "simulation/settling_extension.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

constexpr double kB = 3.0;

// Net inputs P_a = pref_a and P_b = -pload_b on the pair.
Injections pairInputs(double pref_a, double pload_b) { return {{pref_a, 0.0}, {0.0, pload_b}}; }

// From rest (zero inputs, zero angles) to the given inputs at t = 1 s, ending at `duration`.
Scenario pairStep(double pref_a, double pload_b, double duration) {
  return stepScenario(pairInputs(0.0, 0.0), 1.0, pairInputs(pref_a, pload_b), duration);
}

struct Pair {
  double da, db;  // D = 1/R + D' with R_a = 0.5, R_b = 0.25
  [[nodiscard]] double sumInverse() const { return 1.0 / da + 1.0 / db; }
  [[nodiscard]] double steadyFlow(double pa, double pb) const { return (pa / da - pb / db) / sumInverse(); }
};
Pair pairWithLoadDamping(double d_load) { return {2.0 + d_load, 4.0 + d_load}; }

}  // namespace

TEST_CASE(
    "a scenario ending just after its step is extended and settles at the steady state (by hand, two buses)",
    "[settling][extension]") {
  // D' = 10: D_a = 12, D_b = 14; P_a = 1, P_b = -0.5 give P* = (1/12 + 0.5/14) / (1/12 + 1/14) = 10/13.
  const Network pair = twoInverters(10.0, 1.0);
  const Pair p = pairWithLoadDamping(10.0);
  const double steady = p.steadyFlow(1.0, -0.5);
  REQUIRE(steady == Approx(10.0 / 13.0).epsilon(1e-15));
  const Scenario scenario = pairStep(1.0, 0.5, 2.0);  // 1 s after the step; the time constant is ~2.2 s

  SimulationOptions fixed = accurateOptions();
  fixed.extend = false;
  const SimulationResult before = simulate(pair, {}, scenario, fixed);
  REQUIRE(before.status == SimulationStatus::Ok);
  CHECK(before.synchronization == Synchronization::Lost);  // what the fixed duration said
  CHECK(before.final_frequency_spread > 0.05);
  CHECK(before.extension.outcome == ExtensionOutcome::Off);
  CHECK(before.end_time == 2.0);

  const SimulationResult r = simulate(pair, {}, scenario, accurateOptions());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronization == Synchronization::Synchronized);
  CHECK(r.synchronized);
  CHECK(r.extension.outcome == ExtensionOutcome::Settled);
  CHECK(r.extension.nominal_duration == 2.0);
  CHECK(r.extension.cap == Approx(602.0).epsilon(1e-15));  // max(4 x 2, 2 + 600)
  REQUIRE(r.extension.extended_to.has_value());
  CHECK(*r.extension.extended_to == r.end_time);
  // The settling check needs 5 zero-angle time constants 1 / (B (1/D_a + 1/D_b)) after the step.
  CHECK(r.end_time >= 1.0 + 5.0 / (kB * p.sumInverse()));
  CHECK(r.end_time < 100.0);
  CHECK(r.final_frequency_spread < r.spread_band);
  // The identity above at the final state (rounding only), and so |P - P*| < band / (1/D_a + 1/D_b)
  // = 6.5e-4 p.u. from the synchronization band alone.
  REQUIRE(r.lines.size() == 1);
  CHECK(steady - r.lines[0].final_flow == Approx(r.final_frequency_spread / p.sumInverse()).margin(1e-12));
  CHECK(std::abs(r.lines[0].final_flow - steady) < 1e-4 / p.sumInverse());
  // Common frequency (P_a + P_b) / (D_a + D_b) = 0.5 / 26 rad/s, within the final spread.
  for (const BusResult& b : r.buses)
    CHECK(b.final_delta_omega == Approx(0.5 / 26.0).margin(r.final_frequency_spread));
}

TEST_CASE(
    "a CED run ending just after its step is extended too, and settles at findEquilibrium's steady state",
    "[settling][extension]") {
  // CED at a on a-b (pmax 0.7 < the droop flow 10/13, so the ramp is active). With
  // g(P) = gamma(|P|) P / D_a + P / D_b the frequency difference is g(P*) - g(P), and g' >= 1/D_a + 1/D_b
  // (gamma + gamma' |P| >= 1), so |P - P*| <= spread / (1/D_a + 1/D_b).
  const Network pair = twoInverters(10.0, 0.7);
  const Pair p = pairWithLoadDamping(10.0);
  const ControlConfiguration ced{{cedAt(pair, "a", "a-b", 3.0, 0.2)}};
  const Equilibrium eq = findEquilibrium(pair, ced, pairInputs(1.0, 0.5));
  REQUIRE(eq.converged());
  const double steady = kB * std::sin(eq.angles[0] - eq.angles[1]);
  REQUIRE(steady < 0.7);

  const SimulationResult r = simulate(pair, ced, pairStep(1.0, 0.5, 2.0), accurateOptions());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronization == Synchronization::Synchronized);
  CHECK(r.extension.outcome == ExtensionOutcome::Settled);
  REQUIRE(r.extension.extended_to.has_value());
  CHECK(r.end_time > 2.0);
  CHECK(std::abs(r.lines[0].final_flow - steady) <= r.final_frequency_spread / p.sumInverse() + 1e-9);
  CHECK(std::abs(r.lines[0].final_flow - steady) < 1e-4 / p.sumInverse());
}

TEST_CASE("a run whose final inputs have no steady state is judged lost at its end, not extended",
          "[settling][extension]") {
  // P_a = 4, P_b = -4: P* = 4 > B = 3, no steady state; 1 s after the step the angle has not slipped yet.
  const Network pair = twoInverters(10.0, 1.0);
  REQUIRE(pairWithLoadDamping(10.0).steadyFlow(4.0, -4.0) == Approx(4.0).epsilon(1e-15));
  const SimulationResult r = simulate(pair, {}, pairStep(4.0, 4.0, 2.0), SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK_FALSE(r.slip.detected);
  CHECK(r.synchronization == Synchronization::Lost);
  CHECK(r.extension.outcome == ExtensionOutcome::NoSteadyState);
  CHECK_FALSE(r.extension.extended_to.has_value());
  CHECK(r.extension.chunks == 0);
  CHECK(r.end_time == 2.0);
  // Given the time, it does slip: the verdict was right.
  const SimulationResult longer = simulate(pair, {}, pairStep(4.0, 4.0, 30.0), SimulationOptions{});
  CHECK(longer.slip.detected);
  CHECK(longer.synchronization == Synchronization::Lost);
  CHECK(longer.extension.outcome == ExtensionOutcome::NotNeeded);
  CHECK(longer.end_time == 30.0);
}

TEST_CASE("a run heading for a phase slip is extended only until the slip, far below the cap",
          "[settling][extension]") {
  // Constant P_a = 1, P_b = -0.5 (a steady state exists, theta* = asin(10/39)), started beyond the
  // unstable steady state pi - theta*: the angle moves away from it toward pi. It starts outside the
  // principal region, so the dwell clock does not run (simulation_tolerance::kSlipDwellTime: only
  // after having been inside); the slip is its crossing of pi, at 3.69 s.
  const Network pair = twoInverters(10.0, 1.0);
  const double unstable = std::numbers::pi - std::asin(10.0 / 39.0);
  const std::vector<double> start{unstable + 0.05, 0.0};
  const SimulationResult r =
      simulateFrom(pair, {}, constantScenario(pairInputs(1.0, 0.5), 0.5), start, SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.slip.detected);
  CHECK(r.synchronization == Synchronization::Lost);
  CHECK(r.extension.outcome == ExtensionOutcome::Slipped);
  CHECK(r.extension.chunks == 1);
  CHECK(r.slip.first_time >= simulation_tolerance::kSlipDwellTime);
  CHECK(r.slip.first_time < 5.0);
  CHECK(r.end_time >= r.slip.first_time);  // the integration stopped at the step where it slipped
  CHECK(r.end_time - r.slip.first_time < 0.5);
  CHECK(std::abs(r.lines[0].final_angle) >= std::numbers::pi);  // ... where the angle reached pi
  CHECK(r.end_time < 0.01 * r.extension.cap);
}

TEST_CASE("the cap: a run still converging there is inconclusive and ends exactly at the cap",
          "[settling][extension]") {
  // D' = 300 and P* = B (1 - 1e-6), just inside the loadability limit: the zero-angle time constant
  // 1 / (3 (1/302 + 1/304)) = 50.5 s lets the settling check pass at 1 + 252.5 s < the cap 602 s,
  // but the rate at the steady state, B cos(theta*) (1/D_a + 1/D_b) = 2.8e-5 /s, leaves the spread
  // at 2.4e-4 rad/s > the band at 602 s (RK4 by hand: theta(602) = 1.416, theta* = 1.5694).
  const Network pair = twoInverters(300.0, 2.9);
  const double transfer = kB * (1.0 - 1e-6);
  const SimulationResult r = simulate(pair, {}, pairStep(transfer, transfer, 2.0), SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK_FALSE(r.slip.detected);
  CHECK(r.synchronization == Synchronization::Inconclusive);
  CHECK_FALSE(r.synchronized);
  CHECK(r.extension.outcome == ExtensionOutcome::CapReached);
  CHECK(r.extension.cap == Approx(602.0).epsilon(1e-15));
  CHECK(r.end_time == Approx(602.0).epsilon(1e-12));
  REQUIRE(r.extension.extended_to.has_value());
  CHECK(*r.extension.extended_to == r.end_time);
  CHECK(r.final_frequency_spread > r.spread_band);
  CHECK(r.final_frequency_spread == Approx(2.365e-4).epsilon(1e-2));
  CHECK(r.lines[0].final_angle == Approx(1.41608).epsilon(1e-4));
}

TEST_CASE("a settling check longer than the cap allows is inconclusive without an extension",
          "[settling][extension]") {
  // D' = 1e4: the zero-angle time constant 1 / (3 (1/10002 + 1/10004)) = 1667 s needs 8335 s > the cap.
  const Network pair = twoInverters(1e4, 1.0);
  const SimulationResult r = simulate(pair, {}, pairStep(2.0, 1.0, 2.0), SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.final_frequency_spread > r.spread_band);
  CHECK(r.synchronization == Synchronization::Inconclusive);
  CHECK(r.extension.outcome == ExtensionOutcome::BeyondCap);
  CHECK_FALSE(r.extension.extended_to.has_value());
  CHECK(r.end_time == 2.0);
}

TEST_CASE(
    "the extension's decisions: the first chunk by the slowest rate, then growing, and a spread that grew "
    "stops it",
    "[settling][extension]") {
  // The pair of the first case at its final inputs, observed at chosen states (no integration).
  const Network pair = twoInverters(10.0, 1.0);
  const Pair p = pairWithLoadDamping(10.0);
  const ControlConfiguration droop;
  DroopDynamics dynamics(pair, droop);
  dynamics.setInputs(pairInputs(1.0, 0.5));
  detail::RunMonitor monitor(dynamics, droop, 2.0, 0);
  const double zero_angle_rate = kB * p.sumInverse();
  const detail::SettlingCheck check(pair, 1.0, zero_angle_rate);
  detail::SettlingExtension extension(pair, droop, 2.0, check);
  const double steady = p.steadyFlow(1.0, -0.5);
  const double band = 1e-4;  // the predicted COM frequency 0.5 / 26 is below 1 rad/s
  const double rate = kB * std::sqrt(1.0 - std::pow(steady / kB, 2)) * p.sumInverse();

  const auto spreadAt = [&](double theta) { return (steady - kB * std::sin(theta)) * p.sumInverse(); };
  monitor.beginSegment(2.0, std::vector<double>{0.1, 0.0});
  REQUIRE(monitor.lastSpread() == Approx(spreadAt(0.1)).epsilon(1e-12));
  const std::optional<double> first = extension.next(dynamics, monitor);
  REQUIRE(first.has_value());
  // max(what the settling check still needs, the time to 1/10 of the band at the steady state's rate)
  const double needed = 1.0 + 5.0 / zero_angle_rate - 2.0;
  const double predicted = std::log(spreadAt(0.1) / (0.1 * band)) / rate;
  REQUIRE(predicted > needed);
  CHECK(*first - 2.0 == Approx(predicted).epsilon(1e-8));

  // Closer to the steady state but still above the band: the next chunk is at least twice as long.
  monitor.beginSegment(*first, std::vector<double>{0.2, 0.0});
  REQUIRE(monitor.lastSpread() > band);
  const std::optional<double> second = extension.next(dynamics, monitor);
  REQUIRE(second.has_value());
  CHECK(*second - *first >= 2.0 * (*first - 2.0));

  // Further from it than at the last decision: not converging, judged lost.
  monitor.beginSegment(*second, std::vector<double>{0.15, 0.0});
  CHECK_FALSE(extension.next(dynamics, monitor).has_value());
  CHECK(extension.record().outcome == ExtensionOutcome::NotConverging);
  CHECK(extension.record().chunks == 2);
}

TEST_CASE("an extended run's series covers the extension within the sample budget", "[settling][extension]") {
  const Network pair = twoInverters(10.0, 1.0);
  const SimulationResult r = simulate(pair, {}, pairStep(1.0, 0.5, 2.0), accurateOptions(50));
  REQUIRE(r.status == SimulationStatus::Ok);
  REQUIRE(r.extension.extended_to.has_value());
  const std::vector<double>& t = r.series.time;
  REQUIRE(t.size() >= 10);
  CHECK(t.size() <= 50);
  CHECK(t.front() == 0.0);
  CHECK(t.back() == r.end_time);
  // Uniform (the nominal interval 2/49 doubled at each thinning) up to the last point.
  const double interval = t[1] - t[0];
  CHECK(interval >= 2.0 / 49.0);
  for (std::size_t i = 1; i + 1 < t.size(); ++i) CHECK(t[i] - t[i - 1] == Approx(interval).epsilon(1e-9));
  CHECK(t.back() - t[t.size() - 2] <= interval * (1.0 + 1e-9));
  CHECK(r.series.flow.size() == t.size());
  CHECK(r.series.flow.back() == r.lines[0].final_flow);
  CHECK(r.series.delta_omega.size() == 2 * t.size());
  CHECK(r.series.pg.size() == 2 * t.size());
}

TEST_CASE("a run that settles within its duration is exactly what it was without the extension",
          "[settling][extension]") {
  const Network six = sixBusRadial();
  const ControlConfiguration symmetric{{cedAt(six, "3", "3-4", 5.5, 0.2), cedAt(six, "4", "3-4", 5.5, 0.2)}};
  const Scenario& scenario = six.scenarios().front();
  SimulationOptions fixed = accurateOptions(100);
  fixed.extend = false;
  const SimulationResult off = simulate(six, symmetric, scenario, fixed);
  const SimulationResult on = simulate(six, symmetric, scenario, accurateOptions(100));
  REQUIRE(on.synchronization == Synchronization::Synchronized);
  CHECK(on.extension.outcome == ExtensionOutcome::NotNeeded);
  CHECK(off.extension.outcome == ExtensionOutcome::Off);
  CHECK_FALSE(on.extension.extended_to.has_value());
  CHECK(on.end_time == off.end_time);
  CHECK(on.stats.steps == off.stats.steps);
  CHECK(on.series.time == off.series.time);
  CHECK(on.series.flow == off.series.flow);
  for (std::size_t l = 0; l < on.lines.size(); ++l) CHECK(on.lines[l].final_flow == off.lines[l].final_flow);
}

TEST_CASE("generated scenarios too short for the network: extended, every verdict as Theorem 3.1 says",
          "[settling][extension]") {
  // Six-bus radial, generated runs of 3 s (2 s after the step, under half a time constant of 4.4 s):
  // before, most were judged not synchronized. Theorem 3.1 is exact on this tree, so plain droop
  // must synchronize exactly where it admits an equilibrium, and the CED configuration everywhere.
  const Network six = sixBusRadial();
  const Design design = designConfiguration(six, DesignOptions{});
  REQUIRE(design.valid);
  VerificationOptions options;
  options.samples = 10;
  options.duration = 3.0;
  const Verification v = verifyConfiguration(six, controlFromDesign(design), options);
  CHECK(v.extended_runs > 0);
  CHECK(v.ced_failures == 0);
  CHECK(v.droop_inconclusive == 0);
  CHECK(v.prediction_mismatches == 0);
  std::size_t excluded = 0;
  for (const ScenarioVerification& s : v.scenarios) {
    INFO(s.scenario.name);
    CHECK(s.ced.synchronized);
    CHECK(s.ced.end_time <= s.ced.extension.cap);
    CHECK(s.droop.synchronized == !s.prediction.equilibrium_excluded);
    excluded += s.prediction.equilibrium_excluded ? 1 : 0;
  }
  CHECK(v.droop_losses == excluded);
  // The same runs judged at 3 s, as before the extension: many verdicts contradict the theorem.
  options.simulation.extend = false;
  const Verification fixed = verifyConfiguration(six, controlFromDesign(design), options);
  CHECK(fixed.extended_runs == 0);
  CHECK(fixed.ced_failures > 0);
  CHECK(fixed.prediction_mismatches > 0);
}
