#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

// Delta omega_COM (eq. 14) of sample i, from the series and the buses' damping.
double comOfSample(const Network& net, const SimulationResult& r, std::size_t i) {
  double weighted = 0.0, total = 0.0;
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const double d = damping(net.bus(BusIndex{b}));
    weighted += d * r.series.delta_omega[i * net.numBuses() + b];
    total += d;
  }
  return weighted / total;
}

// Samples at these times after the step at t = 1 (series every 0.25 s).
constexpr double kSampleTimes[] = {1.25, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0, 39.75};

Scenario unbalancedLoadShift(const Network& net) {
  Scenario s = net.scenarios()[0];  // load-shift-to-bus-4
  s.steps[0].change.pload.emplace_back(*net.findBus("5"), 0.7);
  return s;
}

const double kD = 10.0 / std::numbers::pi + 0.001;  // every six-bus radial bus

}  // namespace

TEST_CASE("Delta omega_COM is constant under plain droop (Lemma 3.1)", "[com]") {
  const Network net = sixBusRadial();
  // After the step sum P_Ref - sum P0_L = 4 - 4.4; the cut {1,2,3} then needs 1.25 + 0.2 = 1.45 < 1.5,
  // so droop keeps an equilibrium (Theorem 3.1 is exact on a tree).
  Scenario s = net.scenarios()[0];
  s.steps[0].change = {{}, {{*net.findBus("3"), 0.75}, {*net.findBus("4"), 2.25}, {*net.findBus("5"), 0.9}}};
  // Near its loadability this run is still settling at 40 s and would be extended (thinning the
  // 0.25 s sample grid, test_settling_extension.cpp): here the nominal grid is what is read.
  SimulationOptions options = accurateOptions(161);
  options.extend = false;
  const SimulationResult r = simulate(net, {}, s, options);
  REQUIRE(r.status == SimulationStatus::Ok);
  const double predicted = (4.0 - (0.75 + 2.25 + 0.9 + 0.5)) / (6.0 * kD);
  CHECK(r.com.predicted == Approx(predicted).epsilon(1e-12));
  for (const double t : kSampleTimes) {
    const auto i = static_cast<std::size_t>(std::lround(t / 0.25));
    REQUIRE(r.series.time[i] == Approx(t).margin(1e-12));
    INFO("t = " << t);
    CHECK(comOfSample(net, r, i) == Approx(predicted).margin(1e-6));
  }
  CHECK(r.com.max_deviation < 1e-6);
}

TEST_CASE("Delta omega_COM is constant under symmetric CED (Lemma 6.4)", "[com]") {
  const Network net = sixBusRadial();
  const ControlConfiguration symmetric{{cedAt(net, "3", "3-4", 5.5, 0.2), cedAt(net, "4", "3-4", 5.5, 0.2)}};
  const SimulationResult r = simulate(net, symmetric, unbalancedLoadShift(net), accurateOptions(161));
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  REQUIRE(r.ced.size() == 2);
  CHECK(r.ced[0].gamma_peak > 1.5);  // the 3-4 constraint is active
  const double predicted = (4.0 - (0.25 + 2.75 + 0.7 + 0.5)) / (6.0 * kD);
  for (const double t : kSampleTimes) {
    const auto i = static_cast<std::size_t>(std::lround(t / 0.25));
    INFO("t = " << t);
    CHECK(comOfSample(net, r, i) == Approx(predicted).margin(1e-6));
  }
  CHECK(r.com.max_deviation < 1e-6);
}

TEST_CASE("Delta omega_COM moves when an asymmetric CED constraint is active", "[com]") {
  const Network net = sixBusRadial();
  const SimulationResult r =
      simulate(net, {{cedAt(net, "3", "3-4", 9.9, 0.2)}}, net.scenarios()[0], accurateOptions(161));
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.com.predicted == 0.0);  // sum P_Ref = sum P0_L = 4 before and after the step
  double lo = 0.0, hi = 0.0;
  for (const double t : kSampleTimes) {
    const double com = comOfSample(net, r, static_cast<std::size_t>(std::lround(t / 0.25)));
    lo = std::min(lo, com);
    hi = std::max(hi, com);
  }
  // Final value from the closed form of test_equilibrium: (p - 1.75) / (3 D) = -0.0944 rad/s.
  const double p = (33.6 + std::sqrt(33.6 * 33.6 + 4.0 * 44.5 * 3.5)) / (2.0 * 44.5);
  CHECK(r.com.simulated == Approx((p - 1.75) / (3.0 * kD)).margin(1e-6));
  CHECK(hi - lo > 0.05);
  CHECK(r.com.max_deviation > 0.09);
}
