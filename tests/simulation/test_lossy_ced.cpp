// Simulations 6.5/6.6 on a lossy tie line (issue 14 item 3): tests/data/grid_tied3_lossy.yaml,
// the grid-tied network of examples/grid_tied3.yaml with G = 0.5 B on line 2-4 and pmax 1.8 there.
// A CED inverter measures its own end (eq. (1)); with the loss-aware target (cedFlowLimit) the grid
// end of 2-4 stays within pmax too. Checked against an independent backward Euler integration
// (ode_oracle.hpp) that derives the own-end target by its own bisection.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "cedplan/analysis/design.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "ode_oracle.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

constexpr double kPmax = 1.8;   // line 2-4 of the lossy file
constexpr double kB = 4.0, kG = 2.0;

Network lossyGridTied() {
  return loadNetwork(std::filesystem::path(CEDPLAN_SOURCE_DIR) / "tests" / "data" / "grid_tied3_lossy.yaml");
}

// Bus 2's own end P(2,4) when the grid end P(4,2) reaches pmax, power flowing in from the grid
// (V = 1): bisection on phi = delta_4 - delta_2 of G - G cos(phi) + B sin(phi) = pmax.
double ownEndTarget() {
  double lo = 0.0, hi = 1.5;
  for (int i = 0; i < 200; ++i) {
    const double phi = 0.5 * (lo + hi);
    (kG - kG * std::cos(phi) + kB * std::sin(phi) < kPmax ? lo : hi) = phi;
  }
  const double phi = 0.5 * (lo + hi);
  return -(kG - kG * std::cos(phi) - kB * std::sin(phi));  // -P(2,4) at theta = -phi
}

// P(from, to) and P(to, from) of 2-4 at its line angle theta = delta_2 - delta_4 (eq. (1), V = 1).
std::pair<double, double> tieFlows(double theta) {
  return {kG - (kG * std::cos(theta) - kB * std::sin(theta)), kG - (kG * std::cos(theta) + kB * std::sin(theta))};
}

// The scenario table-6.6 as oracle input steps (buses 1, 2, 3, 4).
std::vector<oracle::InputStep> oracleSteps() {
  return {{0.0, {0, 0, 0, 0}, {0, 0, 0, 0}},
          {5.0, {1, 0, 0, 0}, {0, 0, 0, 0}},
          {15.0, {1, 0, 0, 0}, {0, 0, 1, 0}},
          {25.0, {1, 0, 0, 0}, {0, 0, 6, 0}}};
}

oracle::OracleModel oracleModel(const Network& net, const oracle::EndControl& at_bus2) {
  oracle::OracleModel m;
  for (const Bus& b : net.buses())
    m.buses.push_back({b.kind == BusKind::Inverter ? 1.0 / b.droop_gain + b.load_damping : b.load_damping,
                       b.kind == BusKind::Infinite, b.voltage, 0.0, 0.0});
  for (const Line& l : net.lines()) {
    oracle::OracleLine ol{l.from.value(), l.to.value(), l.susceptance, l.conductance, {}, {}};
    if (l.id == "2-4") ol.at_from = at_bus2;
    m.lines.push_back(ol);
  }
  return m;
}

}  // namespace

TEST_CASE("Lossy Simulation 6.5: plain droop slips on 2-4 after the 25 s step", "[scenario][lossy]") {
  const Network net = lossyGridTied();
  const SimulationResult r = simulate(net, {}, net.scenarios()[0], SimulationOptions{});
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK_FALSE(r.synchronized);
  REQUIRE(r.slip.detected);
  CHECK(r.slip.first_time > 25.0);
  REQUIRE(r.slip.lines.size() == 1);
  CHECK(net.line(r.slip.lines[0]).id == "2-4");
}

TEST_CASE("Lossy Simulation 6.6: the loss-aware CED at bus 2 keeps 2-4 within 1.8 at both ends", "[scenario][lossy]") {
  const Network net = lossyGridTied();
  const LineIndex tie = lineId(net, "2-4");
  const double target = ownEndTarget();
  CHECK(target == Approx(1.4541).margin(1e-4));  // 1.8 less the loss at the angle where the grid end reaches 1.8
  CHECK(cedFlowLimit(net, tie, *net.findBus("2")) == Approx(target).epsilon(1e-10));

  // The design sizes gamma_max with the target (eq. (157) with PMax = the own-end limit).
  DesignOptions options;
  KeyLineSet key(net.numLines());
  key.insert(tie);
  options.key = key;
  const Design design = designConfiguration(net, options);
  REQUIRE(design.valid);
  REQUIRE(design.ced.size() == 1);
  const CedDesign& d = design.ced[0];
  CHECK(net.bus(d.assignment.bus).id == "2");
  const double d2 = 1.0 / net.bus(d.assignment.bus).droop_gain + net.bus(d.assignment.bus).load_damping;
  // Asymmetric against the infinite bus (1/D_4 = 0): gamma_max >= D_2 max(tau_max, -tau_min) / PMax.
  CHECK(d.gamma_max_required ==
        Approx(std::max(1.0, d2 * std::max(d.tension.tau_max, -d.tension.tau_min) / target)).epsilon(1e-12));
  CHECK(d.gamma_max_required > d2 * std::max(d.tension.tau_max, -d.tension.tau_min) / kPmax);  // tighter than pmax's
  const ControlConfiguration control = controlFromDesign(design);

  SimulationOptions sim;
  sim.series = true;
  sim.series_samples = 7001;  // every 5 ms
  sim.extend = false;
  const SimulationResult r = simulate(net, control, net.scenarios()[0], sim);
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  CHECK_FALSE(r.slip.detected);

  // Both ends, from the simulated angles: the series' from-end flow P(2,4) inverted for theta
  // (monotone on the principal region), then P(4,2) = G - G cos(theta) - B sin(theta).
  const std::size_t width = net.numLines();
  double max_own = 0.0, max_far = 0.0;
  for (std::size_t i = 0; i < r.series.time.size(); ++i) {
    const double p_from = r.series.flow[i * width + tie.value()];
    double lo = -1.1, hi = 1.5;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      (tieFlows(mid).first < p_from ? lo : hi) = mid;
    }
    max_own = std::max(max_own, std::abs(p_from));
    max_far = std::max(max_far, std::abs(tieFlows(0.5 * (lo + hi)).second));
  }
  CHECK(max_own <= target * 1.001);
  CHECK(max_far <= kPmax * 1.001);
  CHECK(max_far > 1.45);  // pressed: it carries what bus 2's end does, plus the loss
  const auto [final_own, final_far] = tieFlows(r.lines[tie.value()].final_angle);
  CHECK(std::abs(final_far) <= kPmax);
  CHECK(std::abs(final_own) < target);
  CHECK(r.lines[tie.value()].max_abs_flow <= kPmax * 1.001);  // the run's own both-end peak

  // The independent integration agrees, and shows why the target is needed: enforcing pmax at
  // bus 2's own end lets the grid end exceed it.
  const CedControl& c = control.ced[0];
  const oracle::EndControl aware{oracle::Law::Bounded, target, c.gamma_max, c.epsilon, 0.0};
  const oracle::Trajectory o = oracle::integrate(oracleModel(net, aware), std::vector<double>(4, 0.0), 35.0, 1e-3, oracleSteps());
  REQUIRE(o.ok);
  CHECK(o.max_abs_to[tie.value()] <= kPmax * 1.001);
  CHECK(o.max_abs_to[tie.value()] == Approx(max_far).margin(5e-3));
  const double oracle_theta = o.delta.back()[1] - o.delta.back()[3];
  CHECK(r.lines[tie.value()].final_angle == Approx(oracle_theta).margin(1e-6));
  CHECK(r.buses[net.findBus("2")->value()].final_delta_omega == Approx(0.0).margin(1e-6));

  const oracle::EndControl naive{oracle::Law::Bounded, kPmax, c.gamma_max, c.epsilon, 0.0};
  const oracle::Trajectory n = oracle::integrate(oracleModel(net, naive), std::vector<double>(4, 0.0), 35.0, 1e-3, oracleSteps());
  REQUIRE(n.ok);
  CHECK(n.max_abs_from[tie.value()] <= kPmax * 1.001);  // its own end holds...
  CHECK(n.max_abs_to[tie.value()] > kPmax * 1.05);      // ...the grid end does not (1.94)
}
