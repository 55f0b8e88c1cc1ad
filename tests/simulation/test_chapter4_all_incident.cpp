// Simulations 4.1-4.6 (Chapter 4, Tables 4.1/4.2) on the six-bus radial network of
// examples/six_bus_radial.yaml: plain droop (4.1, 4.3, 4.5) and the all-incident-line CED law of
// eq. (51) with epsilon = C = 0.1 (4.2, 4.4, 4.6), each checked against an independent backward
// Euler integration of the same ODE written in the test (ode_oracle.hpp).
//
// Reading of the cases (SPEC §12 errata; where the text is silent, ours):
//  - P_Ref = 1.0 at buses 1, 2, 5, 6 and 0 at buses 3, 4 in every case; P0_L = 0 at buses 1, 2 and
//    0.5 at buses 5, 6, so lines 5-4 and 6-4 carry dPEq = 0.50 in every case (errata).
//  - The inputs are balanced (sum P_Ref = sum P0_L = 4), so dw_COM = 0, and the cases differ in how
//    the load 3.0 of buses 3 and 4 is split: line 3-4 must carry dPEq = 2 - P0_L,3:
//      4.1/4.2: P0_L = (1.25, 1.75), dPEq(3-4) = 0.75 < (1 - eps) pmax: CED inactive;
//      4.3/4.4: P0_L = (0.75, 2.25), dPEq(3-4) = 1.25 in (pmax, C(3-4)) = (1.0, 1.5): droop
//               synchronizes but overloads 3-4, CED holds it below pmax;
//      4.5/4.6: P0_L = (0.25, 2.75), dPEq(3-4) = 1.75 > C = 1.5: Theorem 3.1 excludes an
//               equilibrium, droop slips (SPEC §4's worked example), CED synchronizes.
//  - Chapter 4 gives only the post-step inputs: every case starts at the steady state of an even
//    split P0_L = (1.5, 1.5) (3-4 carries 0.5) and steps to its inputs at t = 1 s; 120 s in all
//    (the tool's extension off, so that both integrations end at the same time).
//  - The CED inverters of 4.2/4.4/4.6 are buses 3 and 4 (the ends of the key line 3-4, as the
//    design places them), each on every incident line.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "ode_oracle.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

constexpr double kEpsilon = 0.1;  // Simulations 4.2/4.4/4.6: epsilon = C = 0.1 (§4.6)
constexpr double kC = 0.1;
constexpr double kStepAt = 1.0;
constexpr double kDuration = 120.0;  // long enough to settle to 1e-9 (slowest droop mode ~ 5.7 s)
constexpr double kOracleStep = 1e-3;  // backward Euler, s

struct Case {
  const char* name;
  double load3, load4;
  bool ced;
};

Injections inputs(const Network& net, double load3, double load4) {
  Injections in{std::vector<double>(net.numBuses(), 0.0), std::vector<double>(net.numBuses(), 0.0)};
  for (const char* id : {"1", "2", "5", "6"}) in.pref[net.findBus(id)->value()] = 1.0;
  for (const char* id : {"5", "6"}) in.pload[net.findBus(id)->value()] = 0.5;
  in.pload[net.findBus("3")->value()] = load3;
  in.pload[net.findBus("4")->value()] = load4;
  return in;
}

ControlConfiguration allIncident(const Network& net) {
  ControlConfiguration control;
  for (const char* id : {"3", "4"}) {
    const BusIndex b = *net.findBus(id);
    control.ced.push_back({b, net.incident(b).front().line, 1.0, kEpsilon, CedLaw::AllIncident, kC});
  }
  return control;
}

// The same network and control, written for the oracle from the example's numbers.
oracle::OracleModel oracleModel(const Network& net, bool ced) {
  oracle::OracleModel m;
  for (const Bus& b : net.buses()) m.buses.push_back({1.0 / b.droop_gain + b.load_damping, false, b.voltage, 0.0, 0.0});
  for (const Line& l : net.lines()) {
    oracle::OracleLine ol{l.from.value(), l.to.value(), l.susceptance, 0.0, {}, {}};
    const oracle::EndControl barrier{oracle::Law::Barrier, l.pmax, 1.0, kEpsilon, kC};
    const bool from_ced = net.bus(l.from).id == "3" || net.bus(l.from).id == "4";
    const bool to_ced = net.bus(l.to).id == "3" || net.bus(l.to).id == "4";
    if (ced && from_ced) ol.at_from = barrier;
    if (ced && to_ced) ol.at_to = barrier;
    m.lines.push_back(ol);
  }
  return m;
}

oracle::InputStep oracleInputs(double at, const Injections& in) { return {at, in.pref, in.pload}; }

// The oracle from its own steady state of the even split (200 s of settling from zero angles),
// then the scenario.
oracle::Trajectory oracleRun(const Network& net, const Case& c) {
  const oracle::OracleModel m = oracleModel(net, c.ced);
  const Injections before = inputs(net, 1.5, 1.5);
  const oracle::Trajectory settle =
      oracle::integrate(m, std::vector<double>(net.numBuses(), 0.0), 200.0, 0.05, {oracleInputs(0.0, before)}, 1e9);
  REQUIRE(settle.ok);
  return oracle::integrate(m, settle.delta.back(), kDuration, kOracleStep,
                           {oracleInputs(0.0, before), oracleInputs(kStepAt, inputs(net, c.load3, c.load4))});
}

SimulationResult toolRun(const Network& net, const Case& c) {
  const Scenario s = stepScenario(inputs(net, 1.5, 1.5), kStepAt, inputs(net, c.load3, c.load4), kDuration);
  SimulationOptions options;
  options.rtol = 1e-9;
  options.atol = 1e-11;
  options.extend = false;
  return simulate(net, c.ced ? allIncident(net) : ControlConfiguration{}, s, options);
}

// The |P(3,4)| = x at which gamma(x) x = t under eq. (51) (bisection; pmax = 1).
double barrierEquilibrium(double t) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double x = 0.5 * (lo + hi);
    const double start = (1.0 - kEpsilon);
    const double g = x <= start ? 1.0 : 1.0 + kC * (x - start) / (1.0 - x);
    (g * x < t ? lo : hi) = x;
  }
  return 0.5 * (lo + hi);
}

double oracleFlow(const Network& net, const oracle::Trajectory& o, const char* line) {
  const Line& l = net.line(lineId(net, line));
  return l.susceptance * std::sin(o.delta.back()[l.from.value()] - o.delta.back()[l.to.value()]);
}

// The tool's and the oracle's settled state agree: every line flow, every bus frequency (with
// dw_COM), every P_G; and the droop inverters share power by eq. (4).
void checkSettled(const Network& net, const SimulationResult& r, const oracle::Trajectory& o) {
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const char* id = net.line(LineIndex{l}).id.c_str();
    INFO("line " << id);
    CHECK(r.lines[l].final_flow == Approx(oracleFlow(net, o, id)).margin(1e-6));
  }
  double com = 0.0, sum_d = 0.0;
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const Bus& bus = net.bus(BusIndex{b});
    const double d = 1.0 / bus.droop_gain + bus.load_damping;
    com += d * o.final_rate[b];
    sum_d += d;
    CHECK(r.buses[b].final_delta_omega == Approx(o.final_rate[b]).margin(1e-7));
  }
  CHECK(com / sum_d == Approx(0.0).margin(1e-7));    // oracle: dw_COM = 0 (balanced inputs, eq. (14))
  CHECK(r.com.predicted == Approx(0.0).margin(1e-12));
  CHECK(r.com.simulated == Approx(0.0).margin(1e-7));
  for (const char* id : {"1", "2", "5", "6"}) {  // Theorem 6.2: P_G = P_Ref - dw / R
    const BusIndex b = *net.findBus(id);
    const double expected = 1.0 - r.buses[b.value()].final_delta_omega / net.bus(b).droop_gain;
    CHECK(r.buses[b.value()].final_pg == Approx(expected).margin(1e-6));
    CHECK(r.buses[b.value()].final_pg == Approx(1.0).margin(1e-6));
  }
}

}  // namespace

TEST_CASE("Simulations 4.1/4.2: 3-4 below the ramp, the all-incident CED changes nothing", "[chapter4][scenario]") {
  const Network net = sixBusRadial();
  for (const Case& c : {Case{"4.1", 1.25, 1.75, false}, Case{"4.2", 1.25, 1.75, true}}) {
    INFO("Simulation " << c.name);
    const SimulationResult r = toolRun(net, c);
    REQUIRE(r.status == SimulationStatus::Ok);
    const oracle::Trajectory o = oracleRun(net, c);
    REQUIRE(o.ok);
    CHECK(r.synchronized);
    checkSettled(net, r, o);
    // Table 4.2: dPEq = 0.75 on 3-4, 1.00 on 1-3 and 2-3 (into 3), 0.50 on 5-4 and 6-4.
    CHECK(r.lines[lineId(net, "3-4").value()].final_flow == Approx(0.75).margin(1e-6));
    CHECK(r.lines[lineId(net, "1-3").value()].final_flow == Approx(1.0).margin(1e-6));
    CHECK(r.lines[lineId(net, "4-5").value()].final_flow == Approx(-0.5).margin(1e-6));
    for (std::size_t l = 0; l < net.numLines(); ++l)
      CHECK(r.lines[l].max_abs_flow == Approx(std::max(o.max_abs_from[l], o.max_abs_to[l])).margin(2e-3));
    if (c.ced) {
      REQUIRE(r.ced.size() == 2);
      for (const CedResult& g : r.ced) CHECK(g.gamma_peak == 1.0);  // every |P| <= 0.9 pmax: eq. (51) is 1
    }
  }
}

TEST_CASE("Simulations 4.3/4.4: droop overloads 3-4 (1.25 > 1.0); all-incident CED holds it", "[chapter4][scenario]") {
  const Network net = sixBusRadial();
  const LineIndex tie = lineId(net, "3-4");
  SECTION("4.3 plain droop") {
    const Case c{"4.3", 0.75, 2.25, false};
    const SimulationResult r = toolRun(net, c);
    REQUIRE(r.status == SimulationStatus::Ok);
    const oracle::Trajectory o = oracleRun(net, c);
    REQUIRE(o.ok);
    CHECK(r.synchronized);
    checkSettled(net, r, o);
    CHECK(r.lines[tie.value()].final_flow == Approx(1.25).margin(1e-6));  // dPEq, above pmax = 1.0
    CHECK(r.lines[tie.value()].max_abs_flow > 1.0 * 1.2);
    CHECK(o.max_abs_from[tie.value()] > 1.2);
  }
  SECTION("4.4 all-incident CED at 3 and 4, epsilon = C = 0.1") {
    const Case c{"4.4", 0.75, 2.25, true};
    const SimulationResult r = toolRun(net, c);
    REQUIRE(r.status == SimulationStatus::Ok);
    const oracle::Trajectory o = oracleRun(net, c);
    REQUIRE(o.ok);
    CHECK(r.synchronized);
    checkSettled(net, r, o);
    // Symmetric enforcement: gamma(x) x = 1.25 at both ends, x = 0.97392 (bisection, eq. (51)).
    const double x = barrierEquilibrium(1.25);
    CHECK(x == Approx(0.97392).margin(1e-5));
    CHECK(r.lines[tie.value()].final_flow == Approx(x).margin(1e-6));
    // The constraint is enforced on every line of both CED inverters (all five), throughout.
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      CHECK(r.lines[l].max_abs_flow < net.line(LineIndex{l}).pmax);
      CHECK(r.lines[l].max_abs_flow == Approx(std::max(o.max_abs_from[l], o.max_abs_to[l])).margin(2e-3));
    }
    // The CED inverters supply what the tie may not: P_G,3 = 0.75 + x - 2, P_G,4 = 2.25 - x - 1.
    CHECK(r.buses[net.findBus("3")->value()].final_pg == Approx(0.75 + x - 2.0).margin(1e-6));
    CHECK(r.buses[net.findBus("4")->value()].final_pg == Approx(2.25 - x - 1.0).margin(1e-6));
    REQUIRE(r.ced.size() == 2);
    CHECK(r.ced[0].gamma_peak > 1.25);
    CHECK(net.line(r.ced[0].line).id == "3-4");  // the pressed line is named
  }
}

TEST_CASE("Simulations 4.5/4.6: droop slips across 3-4 (1.75 > C); all-incident CED synchronizes", "[chapter4][scenario]") {
  const Network net = sixBusRadial();
  const LineIndex tie = lineId(net, "3-4");
  SECTION("4.5 plain droop") {
    const Case c{"4.5", 0.25, 2.75, false};
    const SimulationResult r = toolRun(net, c);
    REQUIRE(r.status == SimulationStatus::Ok);
    const oracle::Trajectory o = oracleRun(net, c);
    REQUIRE(o.ok);
    CHECK_FALSE(r.synchronized);
    REQUIRE(r.slip.detected);
    REQUIRE(r.slip.lines.size() == 1);
    CHECK(r.slip.lines[0] == tie);
    // The oracle slips too: the tie angle passes pi/2 and keeps growing (several turns).
    const Line& l = net.line(tie);
    const double theta = o.delta.back()[l.from.value()] - o.delta.back()[l.to.value()];
    CHECK(theta > 2.0 * M_PI);
    CHECK(r.lines[tie.value()].final_angle > 2.0 * M_PI);
    CHECK(r.lines[tie.value()].max_abs_flow == Approx(1.5).epsilon(1e-6));  // the capacity B V V
  }
  SECTION("4.6 all-incident CED at 3 and 4, epsilon = C = 0.1") {
    const Case c{"4.6", 0.25, 2.75, true};
    const SimulationResult r = toolRun(net, c);
    REQUIRE(r.status == SimulationStatus::Ok);
    const oracle::Trajectory o = oracleRun(net, c);
    REQUIRE(o.ok);
    CHECK(r.synchronized);
    CHECK_FALSE(r.slip.detected);
    checkSettled(net, r, o);
    const double x = barrierEquilibrium(1.75);
    CHECK(x == Approx(0.98851).margin(1e-5));
    CHECK(r.lines[tie.value()].final_flow == Approx(x).margin(1e-6));
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      CHECK(r.lines[l].max_abs_flow < net.line(LineIndex{l}).pmax);
      CHECK(r.lines[l].max_abs_flow == Approx(std::max(o.max_abs_from[l], o.max_abs_to[l])).margin(2e-3));
    }
    CHECK(r.buses[net.findBus("3")->value()].final_pg == Approx(0.25 + x - 2.0).margin(1e-6));
    CHECK(r.buses[net.findBus("4")->value()].final_pg == Approx(2.75 - x - 1.0).margin(1e-6));
  }
}

TEST_CASE("All-incident CED pressed hard against its barrier integrates in a bounded number of steps", "[chapter4][barrier]") {
  // Line 3-4 asked to carry 10 p.u. (pmax 1.0): gamma(x) x = 10 puts x within 1.1e-3 of the
  // barrier, where d gamma / d|P| ~ 8e3 (stiff): the analytic Jacobian's dgamma/dP terms keep
  // CVODE's Newton iteration converging with long steps (344 steps here).
  const Network net = sixBusRadial();
  const Injections before = inputs(net, 1.5, 1.5);
  Injections after = inputs(net, -8.0, 11.0);  // a source at 3, a sink at 4: 3-4 pressed by 10
  const Scenario s = stepScenario(before, kStepAt, after, kDuration);
  const SimulationResult r = simulate(net, allIncident(net), s, SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  const double x = barrierEquilibrium(10.0);
  CHECK(1.0 - x < 1.2e-3);
  CHECK(r.lines[lineId(net, "3-4").value()].final_flow == Approx(x).margin(1e-7));
  CHECK(r.lines[lineId(net, "3-4").value()].max_abs_flow < 1.0);
  CHECK(r.stats.steps < 3000);           // a few hundred in practice
  CHECK(r.stats.nonlinear_failures < 50);
}
