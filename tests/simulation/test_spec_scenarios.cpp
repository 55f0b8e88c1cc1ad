#include <catch2/catch.hpp>
#include <algorithm>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {
std::vector<std::string> busIds(const Network& net, const std::vector<BusIndex>& buses) {
  std::vector<std::string> ids;
  for (const BusIndex b : buses) ids.push_back(net.bus(b).id);
  return ids;
}
}  // namespace

TEST_CASE("Six-bus radial load-shift-to-bus-4: plain droop slips on line 3-4", "[scenario]") {
  const Network net = sixBusRadial();
  const Scenario& scenario = net.scenarios()[0];
  // Theorem 3.1 predicts it: the cut {1,2,3} needs 1.75 > C(3-4) = 1.5 after the step.
  const CutCheck cuts = checkCuts(net, inputsAt(scenario, net.numBuses(), 2.0));
  CHECK(cuts.equilibrium_excluded);

  const SimulationResult r = simulate(net, {}, scenario, SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK_FALSE(r.synchronized);
  REQUIRE(r.slip.detected);
  CHECK(r.slip.first_time > 1.0);
  REQUIRE(r.slip.lines.size() == 1);
  CHECK(net.line(r.slip.lines[0]).id == "3-4");
  REQUIRE(r.slip.groups.size() == 2);
  CHECK(busIds(net, r.slip.groups[0]) == std::vector<std::string>{"1", "2", "3"});
  CHECK(busIds(net, r.slip.groups[1]) == std::vector<std::string>{"4", "5", "6"});
  CHECK(r.final_frequency_spread > 0.01);
  // Before the step the tie carries 0.75 (= 2 - 1.25); slipping, it reaches the capacity 1.5.
  CHECK(r.lines[lineId(net, "3-4").value()].max_abs_flow == Approx(1.5).epsilon(1e-6));
}

TEST_CASE("Six-bus radial load-shift-to-bus-4: CED at bus 3 synchronizes and holds 3-4 to pmax", "[scenario]") {
  const Network net = sixBusRadial();
  const SimulationResult r =
      simulate(net, {{cedAt(net, "3", "3-4", 9.9, 0.2)}}, net.scenarios()[0], SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  CHECK_FALSE(r.slip.detected);
  const LineResult& tie = r.lines[lineId(net, "3-4").value()];
  CHECK(tie.max_abs_flow <= 1.0 * 1.001);  // pmax = 1.0, +0.1%
  CHECK(tie.max_abs_flow > 0.8);           // the ramp of eq. (138) is active
  CHECK(r.settling_time > 1.0);
  CHECK(r.settling_time < 40.0);
  REQUIRE(r.ced.size() == 1);
  CHECK(r.ced[0].gamma_peak > 1.0);
  CHECK(r.ced[0].gamma_peak <= 9.9);
  // At the post-step equilibrium bus 3 absorbs 1.5037 p.u. (eq. 138 ramp; closed form in
  // test_equilibrium): beyond its pg_min = -1, so the report must flag the rating.
  CHECK(r.ced[0].pg_min_seen == Approx(-1.5037).margin(1e-4));
  CHECK_FALSE(r.ced[0].within_rating);
}

TEST_CASE("Grid-tied3 table-6.6: CED at bus 2 on 2-4 synchronizes at zero frequency", "[scenario]") {
  const Network net = gridTied3();
  const double gamma_max = 1.1 * 19.0 / 3.5;
  const SimulationResult r =
      simulate(net, {{cedAt(net, "2", "2-4", gamma_max, 0.2)}}, net.scenarios()[0], SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  CHECK(r.stats.restarts == 3);  // one CVodeReInit per step time
  for (const BusResult& bus : r.buses) CHECK(std::abs(bus.final_delta_omega) < 1e-6);
  CHECK(r.lines[lineId(net, "2-4").value()].max_abs_flow <= 3.5);
  // The CED inverter supplies what the tie may not: its P_G exceeds pg_max = 2 (SPEC §9 rating).
  REQUIRE(r.ced.size() == 1);
  CHECK(r.ced[0].pg_max_seen > 2.0);
  CHECK_FALSE(r.ced[0].within_rating);
}

TEST_CASE("Grid-tied3 table-6.6: plain droop loses synchronization after the last step", "[scenario]") {
  const Network net = gridTied3();
  const SimulationResult r = simulate(net, {}, net.scenarios()[0], SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK_FALSE(r.synchronized);
  REQUIRE(r.slip.detected);
  CHECK(r.slip.first_time > 25.0);
  REQUIRE(r.slip.lines.size() == 1);
  CHECK(net.line(r.slip.lines[0]).id == "2-4");
  REQUIRE(r.slip.groups.size() == 2);
  CHECK(busIds(net, r.slip.groups[0]) == std::vector<std::string>{"1", "2", "3"});
  CHECK(busIds(net, r.slip.groups[1]) == std::vector<std::string>{"4"});
}
