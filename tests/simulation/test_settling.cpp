// The synchronization verdict on the network's own scales (issue 15 item 7): a run that only
// looks synchronized because its dynamics are slow is inconclusive, and a generated scenario
// lasts long enough for the check.
#include <catch2/catch.hpp>
#include <cmath>

#include "cedplan/simulation/main_job.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "cedplan/simulation/verification.hpp"
#include "cedplan/report/outcome_text.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;

namespace {

// The six-bus radial network with every droop gain R scaled by `factor`.
Network withDroopGains(const Network& net, double factor) {
  std::vector<Bus> buses = net.buses();
  for (Bus& b : buses)
    if (b.kind == BusKind::Inverter) b.droop_gain *= factor;
  return Network(net.name(), buses, net.lines(), net.scenarios());
}

// Theorem 3.2 at zero angles on two inverter buses joined by one line: -D^-1 L has the
// nonzero eigenvalue B V^2 (1/D1 + 1/D2).
TEST_CASE("the settling time scale: Theorem 3.2 at zero angles, by hand on two buses", "[settling]") {
  const Network net = cedplan::testing::twoInverters(0.001, 1.0);  // D = 2.001 and 4.001
  const auto rate = fastestSlowestDecayRate(net);
  REQUIRE(rate.has_value());
  CHECK(*rate == Approx(3.0 * (1.0 / 2.001 + 1.0 / 4.001)).epsilon(1e-12));
}

}  // namespace

TEST_CASE("tiny droop gains: a run that barely moved is inconclusive, not synchronized", "[settling]") {
  const Network six = testing::sixBusRadial();
  const Network slow = withDroopGains(six, 1e-9);  // D ~ 3e9: time constants of ~1e9 s
  const Scenario& scenario = slow.scenarios().front();
  const SimulationResult r = simulate(slow, {}, scenario, SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.final_frequency_spread < 1e-6);  // the old fixed band would have called it synchronized
  CHECK(r.synchronization == Synchronization::Inconclusive);
  CHECK_FALSE(r.synchronized);
  REQUIRE(r.slowest_time_constant.has_value());
  CHECK(*r.slowest_time_constant > 1e8);
  // The same network at its own gains settles within the scenario: synchronized under CED.
  const SimulationResult normal = simulate(six, {}, six.scenarios().front(), SimulationOptions{});
  CHECK(normal.synchronization != Synchronization::Inconclusive);
}

TEST_CASE("run on the slow network says inconclusive in its verdict instead of valid", "[settling]") {
  const Network slow = withDroopGains(testing::sixBusRadial(), 1e-9);
  MainJobOptions options;
  options.verification.samples = 2;
  options.verification.stress = false;
  const MainJob job = runMainJob(slow, options);
  CHECK(job.verdict == Verdict::Invalid);
  bool inconclusive = false;
  for (const VerdictReason& r : job.reasons) inconclusive = inconclusive || r.kind == VerdictReasonKind::CedInconclusive;
  CHECK(inconclusive);
  bool said = false;
  for (const std::string& text : verdictReasons(slow, job))
    said = said || text.find("inconclusive: the network's slowest mode has a time constant of") != std::string::npos;
  CHECK(said);
  CHECK(job.verification.droop_losses == 0);  // not counted as losses either
  CHECK(job.verification.droop_inconclusive > 0);
}

TEST_CASE("the spread band scales with the frequency the network settles at", "[settling]") {
  const Network six = testing::sixBusRadial();
  const SimulationResult r = simulate(six, {}, six.scenarios().front(), SimulationOptions{});
  CHECK(r.spread_band == Approx(1e-4 * std::max(1.0, std::abs(r.com.predicted))));
}
