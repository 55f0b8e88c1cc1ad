#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

// Eigenvalues of a symmetric matrix by cyclic Jacobi rotations (independent of the library).
std::vector<double> symmetricEigenvalues(std::vector<std::vector<double>> a) {
  const std::size_t n = a.size();
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) off += a[p][q] * a[p][q];
    if (off < 1e-30) break;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) {
        if (std::abs(a[p][q]) < 1e-300) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (std::size_t k = 0; k < n; ++k) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < n; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
  }
  std::vector<double> ev(n);
  for (std::size_t i = 0; i < n; ++i) ev[i] = a[i][i];
  std::sort(ev.begin(), ev.end());
  return ev;
}

// Theorem 3.2: the spectrum of D^-1 L_W, L_W weighted by B V V cos(theta) at the equilibrium,
// over the non-infinite buses (an infinite bus grounds its neighbours). Computed on the
// symmetric similar matrix D^-1/2 L_W D^-1/2. Returns mu >= 0, ascending (decay rates).
std::vector<double> decayRates(const Network& net, const Equilibrium& eq) {
  std::vector<std::size_t> state(net.numBuses(), SIZE_MAX);
  std::vector<double> d;
  for (std::size_t b = 0; b < net.numBuses(); ++b)
    if (net.bus(BusIndex{b}).kind != BusKind::Infinite) {
      state[b] = d.size();
      d.push_back(damping(net.bus(BusIndex{b})));
    }
  std::vector<std::vector<double>> m(d.size(), std::vector<double>(d.size(), 0.0));
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    const double w = net.capacity(LineIndex{l}) * std::cos(eq.angles[line.from.value()] - eq.angles[line.to.value()]);
    const std::size_t i = state[line.from.value()], j = state[line.to.value()];
    if (i != SIZE_MAX) m[i][i] += w / d[i];
    if (j != SIZE_MAX) m[j][j] += w / d[j];
    if (i != SIZE_MAX && j != SIZE_MAX) {
      m[i][j] -= w / std::sqrt(d[i] * d[j]);
      m[j][i] -= w / std::sqrt(d[i] * d[j]);
    }
  }
  return symmetricEigenvalues(m);
}

// Perturbs the equilibrium of `inputs`, simulates, fits log ||Delta omega(t)|| on a window where
// only the slowest mode is left, and returns (fitted rate, predicted rate).
std::pair<double, double> fittedAndPredicted(const Network& net, const Injections& inputs) {
  const Equilibrium eq = findEquilibrium(net, {}, inputs);
  REQUIRE(eq.converged());
  const std::vector<double> mu = decayRates(net, eq);
  const bool grid = net.infiniteBus().has_value();
  const std::size_t slowest = grid ? 0 : 1;  // without a grid, mu_0 = 0 is the common rotation
  REQUIRE(mu[slowest] > 1e-6);
  const double gap = mu[slowest + 1] - mu[slowest];
  // Window: faster modes down by e^-12 relative, then two slowest time constants.
  const double t1 = 12.0 / gap, t2 = t1 + 2.0 / mu[slowest];
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> start = eq.angles;
  for (std::size_t b = 0; b < start.size(); ++b)
    if (net.bus(BusIndex{b}).kind != BusKind::Infinite) start[b] += 0.02 * unit(rng);
  SimulationOptions options = accurateOptions(801);
  options.atol = 1e-14;
  const SimulationResult r = simulateFrom(net, {}, constantScenario(inputs, t2), start, options);
  REQUIRE(r.status == SimulationStatus::Ok);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int count = 0;
  for (std::size_t i = 0; i < r.series.time.size(); ++i) {
    const double t = r.series.time[i];
    if (t < t1) continue;
    double norm2 = 0.0;
    for (std::size_t b = 0; b < net.numBuses(); ++b) norm2 += std::pow(r.series.delta_omega[i * net.numBuses() + b], 2);
    const double y = 0.5 * std::log(norm2);
    sx += t; sy += y; sxx += t * t; sxy += t * y;
    ++count;
  }
  REQUIRE(count > 50);
  const double slope = (count * sxy - sx * sy) / (count * sxx - sx * sx);
  return {-slope, mu[slowest]};
}

}  // namespace

TEST_CASE("Decay near a stable equilibrium matches the slowest eigenvalue of -D^-1 L_W (Theorem 3.2)", "[decay]") {
  SECTION("six-bus radial at the scenario's initial inputs (no infinite bus)") {
    const Network net = sixBusRadial();
    const auto [fitted, predicted] = fittedAndPredicted(net, inputsAt(net.scenarios()[0], net.numBuses(), 0.0));
    INFO("fitted " << fitted << " predicted " << predicted);
    CHECK(fitted == Approx(predicted).epsilon(0.02));
  }
  SECTION("grid-tied3 after the second step (stiff network bus 3, infinite bus 4)") {
    const Network net = gridTied3();
    const auto [fitted, predicted] = fittedAndPredicted(net, inputsAt(net.scenarios()[0], net.numBuses(), 20.0));
    INFO("fitted " << fitted << " predicted " << predicted);
    CHECK(fitted == Approx(predicted).epsilon(0.02));
  }
}
