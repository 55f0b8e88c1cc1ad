// The gain laws of a CED inverter: the barrier gain of Chapter 4's all-incident-line law
// (eq. (51), our restatement in docs/file-format.md), its slope, the analytic Jacobian of the
// dynamics under it, its behaviour at the barrier, and the loss-aware own-end limit.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

TEST_CASE("Barrier gain of eq. (51): 1 below the ramp, the restated rational form on it, +inf at pmax", "[gain]") {
  const double pmax = 2.0, eps = 0.1, c = 0.1;  // ramp starts at 1.8
  CHECK(barrierGain(0.0, pmax, eps, c) == 1.0);
  CHECK(barrierGain(1.8, pmax, eps, c) == 1.0);
  // 1 + C (|P| - 1.8) / (2 - |P|): at 1.9 it is 1 + 0.1 * 0.1 / 0.1 = 1.1; at 1.99, 1 + 0.1 * 0.19 / 0.01 = 2.9.
  CHECK(barrierGain(1.9, pmax, eps, c) == Approx(1.1).epsilon(1e-14));
  CHECK(barrierGain(1.99, pmax, eps, c) == Approx(2.9).epsilon(1e-12));
  CHECK(barrierGain(1.999999, pmax, eps, c) > 1e4);  // unbounded as |P| -> pmax
  CHECK(std::isinf(barrierGain(2.0, pmax, eps, c)));
  CHECK(std::isinf(barrierGain(3.0, pmax, eps, c)));
  CHECK(std::isinf(barrierGainSlope(2.0, pmax, eps, c)));
  CHECK_FALSE(std::isnan(barrierGain(std::numeric_limits<double>::infinity(), pmax, eps, c)));
  // Increasing on the ramp.
  double last = 1.0;
  for (double x = 1.8; x < 1.9999; x += 1e-3) {
    const double g = barrierGain(x, pmax, eps, c);
    CHECK(g >= last);
    last = g;
  }
}

TEST_CASE("Barrier gain slope equals central differences of the gain", "[gain]") {
  const double pmax = 1.0, eps = 0.1, c = 0.1;
  for (const double x : {0.5, 0.91, 0.95, 0.99, 0.999}) {
    INFO("|P| = " << x);
    const double h = 1e-4 * (pmax - x);
    const double fd = (barrierGain(x + h, pmax, eps, c) - barrierGain(x - h, pmax, eps, c)) / (2.0 * h);
    CHECK(barrierGainSlope(x, pmax, eps, c) == Approx(fd).epsilon(1e-6).margin(1e-12));
  }
  // Closed form C eps pmax / (pmax - |P|)^2 at 0.99: 0.1 * 0.1 / 1e-4 = 100.
  CHECK(barrierGainSlope(0.99, pmax, eps, c) == Approx(100.0).epsilon(1e-10));
}

TEST_CASE("Dynamics under all-incident CED: analytic Jacobian equals central differences near the barrier", "[jacobian][gain]") {
  const Network net = sixBusRadial();
  ControlConfiguration control;
  for (const char* id : {"3", "4"}) {
    const BusIndex b = *net.findBus(id);
    control.ced.push_back({b, net.incident(b).front().line, 1.0, 0.1, CedLaw::AllIncident, 0.1});
  }
  DroopDynamics dynamics(net, control);
  Injections in{std::vector<double>(6, 0.0), std::vector<double>(6, 0.0)};
  in.pref = {1, 1, 0, 0, 1, 1};
  in.pload = {0, 0, 0.25, 2.75, 0.5, 0.5};
  dynamics.setInputs(in);
  const std::size_t n = dynamics.numStates();
  // Angles with 3-4 at |P| = 0.995 pmax (theta = asin(0.995 / 1.5)), 1-3 at 0.97 pmax, 4-6 below the ramp.
  std::vector<double> y(n, 0.0);
  y[dynamics.stateOf(*net.findBus("4"))] = -std::asin(0.995 / 1.5);
  y[dynamics.stateOf(*net.findBus("1"))] = std::asin(0.97 * 1.5 / 2.0);
  y[dynamics.stateOf(*net.findBus("5"))] = y[dynamics.stateOf(*net.findBus("4"))] + 0.2;
  y[dynamics.stateOf(*net.findBus("6"))] = y[dynamics.stateOf(*net.findBus("4"))] - 0.3;
  REQUIRE_FALSE(dynamics.beyondBarrier(y));
  const JacobianPattern& p = dynamics.jacobianPattern();
  std::vector<double> values(p.column.size());
  dynamics.jacobianValues(y, values);
  std::vector<double> dense(n * n, 0.0);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t k = p.row_start[r]; k < p.row_start[r + 1]; ++k) dense[r * n + p.column[k]] = values[k];
  const double h = 1e-8;
  std::vector<double> plus(n), minus(n);
  double largest = 0.0;
  for (std::size_t col = 0; col < n; ++col) {
    std::vector<double> yp = y, ym = y;
    yp[col] += h;
    ym[col] -= h;
    dynamics.derivative(yp, plus);
    dynamics.derivative(ym, minus);
    for (std::size_t r = 0; r < n; ++r) {
      const double fd = (plus[r] - minus[r]) / (2.0 * h);
      INFO("d rate[" << r << "] / d state[" << col << "]");
      CHECK(dense[r * n + col] == Approx(fd).epsilon(1e-5).margin(1e-6));
      largest = std::max(largest, std::abs(dense[r * n + col]));
    }
  }
  // The dgamma/dP term dominates at 0.995 pmax: d(gamma P)/dP = gamma + gamma' |P| ~ 200, times
  // B cos(theta) / D ~ 0.35: far above the plain droop entries (~1).
  CHECK(largest > 50.0);
}

TEST_CASE("A state at or beyond the barrier: rate +inf at the CED bus, never NaN; simulate reports it", "[gain][barrier]") {
  const Network net = sixBusRadial();
  ControlConfiguration control;
  for (const char* id : {"3", "4"}) {
    const BusIndex b = *net.findBus(id);
    control.ced.push_back({b, net.incident(b).front().line, 1.0, 0.1, CedLaw::AllIncident, 0.1});
  }
  DroopDynamics dynamics(net, control);
  dynamics.setInputs({std::vector<double>(6, 0.0), std::vector<double>(6, 0.0)});
  std::vector<double> y(dynamics.numStates(), 0.0);
  // 3-4 beyond pmax = 1 in one direction, and 1-3 beyond 1.5 in the other: inf - inf at bus 3.
  y[dynamics.stateOf(*net.findBus("3"))] = 0.9;
  y[dynamics.stateOf(*net.findBus("1"))] = 0.9 + 1.0;
  y[dynamics.stateOf(*net.findBus("2"))] = 0.9;
  CHECK(dynamics.beyondBarrier(y));
  std::vector<double> rate(dynamics.numStates());
  dynamics.derivative(y, rate);
  for (const double r : rate) CHECK_FALSE(std::isnan(r));
  CHECK(std::isinf(rate[dynamics.stateOf(*net.findBus("3"))]));

  // Started beyond it, a run is a failure with a message, not numbers.
  std::vector<double> start(net.numBuses(), 0.0);
  start[net.findBus("3")->value()] = 0.9;
  const SimulationResult r = simulateFrom(net, control, constantScenario({std::vector<double>(6, 0.0), std::vector<double>(6, 0.0)}, 5.0),
                                          start, SimulationOptions{});
  CHECK(r.status != SimulationStatus::Ok);
  CHECK_FALSE(r.message.empty());
}

TEST_CASE("Loss-aware own-end limit: the far end reaches pmax exactly when the own end reaches it", "[gain][lossy]") {
  // A line 1-2 with B = 4, G = 2, V = 1.0 and 1.05, pmax 1.8 (bus 1 the CED end).
  std::vector<Bus> buses(2);
  for (std::size_t i = 0; i < 2; ++i) {
    buses[i].id = std::to_string(i + 1);
    buses[i].kind = BusKind::Inverter;
    buses[i].droop_gain = 0.3;
    buses[i].pg_min = -5;
    buses[i].pg_max = 5;
    buses[i].pl_max = 5;
  }
  buses[1].voltage = 1.05;
  Line line;
  line.id = "1-2";
  line.from = BusIndex{0};
  line.to = BusIndex{1};
  line.susceptance = 4.0;
  line.conductance = 2.0;
  line.pmax = 1.8;
  const Network net("lossy pair", buses, {line});
  for (const BusIndex own : {BusIndex{0}, BusIndex{1}}) {
    const BusIndex far{1 - own.value()};
    const double vk = net.bus(own).voltage, vm = net.bus(far).voltage;
    // Independently: bisection on phi = delta_far - delta_own for P(far, own) = pmax, then P(own, far).
    const auto p_far = [&](double phi) { return vm * vm * 2.0 - vk * vm * (2.0 * std::cos(phi) - 4.0 * std::sin(phi)); };
    double lo = 0.0, hi = 1.5;
    for (int i = 0; i < 200; ++i) ((p_far(0.5 * (lo + hi)) < 1.8) ? lo : hi) = 0.5 * (lo + hi);
    const double phi = 0.5 * (lo + hi);
    const double own_end = -(vk * vk * 2.0 - vk * vm * (2.0 * std::cos(-phi) - 4.0 * std::sin(-phi)));
    INFO("CED end " << net.bus(own).id);
    CHECK(cedFlowLimit(net, LineIndex{0}, own) == Approx(own_end).epsilon(1e-10));
    CHECK(own_end < 1.8);
  }
  // Lossless: pmax itself.
  Line lossless = line;
  lossless.conductance = 0.0;
  CHECK(cedFlowLimit(Network("lossless pair", buses, {lossless}), LineIndex{0}, BusIndex{0}) == 1.8);
}
