#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

// The final simulated state equals the Newton equilibrium of the final inputs to 1e-6: angles
// relative to the equilibrium's reference bus (the infinite bus, else the first bus) and every
// bus's frequency offset.
void checkSteadyState(const Network& net, const ControlConfiguration& control, const Scenario& scenario) {
  const SimulationResult r = simulate(net, control, scenario, accurateOptions());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  const Equilibrium eq =
      findEquilibrium(net, control, inputsAt(scenario, net.numBuses(), scenario.duration));
  REQUIRE(eq.converged());
  const bool grid = net.infiniteBus().has_value();
  const double reference = grid ? 0.0 : r.buses[0].final_angle;
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    INFO("bus " << net.bus(BusIndex{b}).id);
    CHECK(r.buses[b].final_angle - reference == Approx(eq.angles[b]).margin(1e-6));
    const double expected_omega = net.bus(BusIndex{b}).kind == BusKind::Infinite ? 0.0 : eq.frequency;
    CHECK(r.buses[b].final_delta_omega == Approx(expected_omega).margin(1e-6));
  }
  // A plain droop inverter's power from the power balance obeys the droop law, eq. (4).
  const Injections final_inputs = inputsAt(scenario, net.numBuses(), scenario.duration);
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const Bus& bus = net.bus(BusIndex{b});
    const bool ced = std::any_of(control.ced.begin(), control.ced.end(), [&](const CedControl& c) { return c.bus.value() == b; });
    if (bus.kind != BusKind::Inverter || ced) continue;
    INFO("bus " << bus.id);
    CHECK(r.buses[b].final_pg ==
          Approx(final_inputs.pref[b] - r.buses[b].final_delta_omega / bus.droop_gain).margin(1e-9));
  }
}



}  // namespace

TEST_CASE("Simulated steady state equals the Newton equilibrium: six-bus radial, droop and CED", "[steady]") {
  const Network net = sixBusRadial();
  // From the scenario's initial inputs to a shifted, unbalanced load (Delta omega_COM != 0).
  const Injections before = inputsAt(net.scenarios()[0], net.numBuses(), 0.0);
  Injections after = before;
  after.pload[2] = 1.0;  // tie 3-4 then carries 1.15 of its capacity 1.5: slowest decay ~0.2/s
  after.pload[3] = 2.0;
  after.pload[4] = 0.8;
  checkSteadyState(net, {}, stepScenario(before, 1.0, after, 80.0));
  // The SPEC scenario under asymmetric CED at bus 3 (the 3-4 constraint active).
  checkSteadyState(net, {{cedAt(net, "3", "3-4", 9.9, 0.2)}}, net.scenarios()[0]);
}

TEST_CASE("Simulated steady state equals the Newton equilibrium: grid-tied3 under CED", "[steady]") {
  const Network net = gridTied3();
  checkSteadyState(net, {{cedAt(net, "2", "2-4", 1.1 * 19.0 / 3.5, 0.2)}}, net.scenarios()[0]);
}

TEST_CASE("Simulated steady state equals the Newton equilibrium: random mesh, lossless and lossy", "[steady]") {
  const Network net = randomNetwork({12, 6, 0.25, false}, 21);
  std::mt19937_64 rng(7);
  const Injections before = scaledRandom(net, rng, 0.3);
  const Injections after = scaledRandom(net, rng, 0.3);
  checkSteadyState(net, {}, stepScenario(before, 1.0, after, 60.0));
  checkSteadyState(withConductance(net, 0.1), {}, stepScenario(before, 1.0, after, 60.0));
}

TEST_CASE("Sparse path (Cholesky, lossless plain droop): a 90-bus mesh reaches its Newton equilibrium", "[steady]") {
  const Network net = randomNetwork({90, 30, 0.2, true}, 22);
  REQUIRE(net.numBuses() - 1 > 60);  // above kSparseJacobianStates
  std::mt19937_64 rng(8);
  const Injections before = scaledRandom(net, rng, 0.2);
  const Injections after = scaledRandom(net, rng, 0.2);
  const Scenario scenario = stepScenario(before, 1.0, after, 800.0);  // slowest mode decays at ~0.03/s
  const SimulationResult r = simulate(net, {}, scenario, accurateOptions());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.stats.sparse);
  checkSteadyState(net, {}, scenario);
}

TEST_CASE("a step at t = 0 is a step from the steady state of the initial inputs, not folded into it",
          "[simulation]") {
  // Inverter a (R = 0.5, so D_a = 1/R = 2; D' = 0) tied to an infinite bus g by B = 2. With
  // Delta omega = 0 at the grid, the steady state of P_Ref,a has 2 sin(delta_a) = P_Ref,a and
  // P_G,a = P_Ref,a (eq. 4 with Delta omega_a = 0). Initial P_Ref,a = 0.2 (delta = asin 0.1),
  // stepped at t = 0 to 0.6 (delta = asin 0.3): the flow rises from 0.2 to 0.6 with the time
  // constant D_a / (B cos delta) ~ 1.05 s, so 30 s settle it.
  Bus a;
  a.id = "a";
  a.kind = BusKind::Inverter;
  a.droop_gain = 0.5;
  a.pg_min = -1.0;
  a.pg_max = 1.0;
  a.pl_max = 1.0;
  Bus g;
  g.id = "g";
  g.kind = BusKind::Infinite;
  g.pg_min = -std::numeric_limits<double>::infinity();
  g.pg_max = std::numeric_limits<double>::infinity();
  const Network net("tie", {a, g}, {{"a-g", BusIndex{0}, BusIndex{1}, 2.0, 1.0, 0.0}}, {});
  Scenario s;
  s.name = "step-at-0";
  s.duration = 30.0;
  s.initial.pref = {{BusIndex{0}, 0.2}};
  s.steps.push_back({0.0, {{{BusIndex{0}, 0.6}}, {}}});

  const SimulationResult r = simulate(net, {}, s, accurateOptions(301));
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  REQUIRE(r.initial_equilibrium.has_value());
  CHECK(r.initial_equilibrium->angles[0] == Approx(std::asin(0.1)).margin(1e-9));
  REQUIRE(r.series.flow.size() == 301);
  CHECK(r.series.time.front() == 0.0);
  CHECK(r.series.flow.front() == Approx(0.2).margin(1e-9));  // the state at t = 0: before the step acts
  // dP/dt = B cos(delta) delta' = cos(delta) (0.6 - P), cos(delta) = sqrt(1 - (P/2)^2) in
  // [0.954, 0.995] on the way: at t = 1 s, P lies in [0.6 - 0.4 e^-0.954, 0.6 - 0.4 e^-0.995].
  CHECK(r.series.time[10] == Approx(1.0).margin(1e-12));
  CHECK(r.series.flow[10] > 0.6 - 0.4 * std::exp(-0.954));
  CHECK(r.series.flow[10] < 0.6 - 0.4 * std::exp(-0.995));
  CHECK(r.lines[0].final_flow == Approx(0.6).margin(1e-6));
  CHECK(r.buses[0].final_angle == Approx(std::asin(0.3)).margin(1e-6));
  CHECK(r.buses[0].final_pg == Approx(0.6).margin(1e-6));
  CHECK(r.lines[0].max_abs_flow == Approx(0.6).margin(1e-6));  // first order: no overshoot
  CHECK(r.settling_time > 0.0);                                // the frequency moved after t = 0
}
