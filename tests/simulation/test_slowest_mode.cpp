// The sparse slowest mode (shift-invert Lanczos) against a dense eigen-decomposition of the same
// symmetric matrix computed here (cyclic Jacobi rotations, an independent method), on small networks of every kind: radial and meshed, with and
// without an infinite bus, lossless and lossy, at zero angles and at steady states.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/slowest_mode.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

// Every eigenvalue of the dense symmetric matrix `a` (row-major, n x n) by cyclic Jacobi
// rotations: accurate to rounding relative to the matrix norm.
std::vector<double> jacobiEigenvalues(std::vector<double> a, std::size_t n) {
  const auto at = [&](std::size_t i, std::size_t j) -> double& { return a[i * n + j]; };
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0, total = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) (i == j ? total : off) += at(i, j) * at(i, j);
    if (off <= 1e-30 * (total + off)) break;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) {
        if (at(p, q) == 0.0) continue;
        const double theta = (at(q, q) - at(p, p)) / (2.0 * at(p, q));
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (std::size_t k = 0; k < n; ++k) {  // columns p, q
          const double akp = at(k, p), akq = at(k, q);
          at(k, p) = c * akp - s * akq;
          at(k, q) = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < n; ++k) {  // rows p, q
          const double apk = at(p, k), aqk = at(q, k);
          at(p, k) = c * apk - s * aqk;
          at(q, k) = s * apk + c * aqk;
        }
      }
  }
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) values[i] = at(i, i);
  return values;
}

// The dense reference: every eigenvalue of the symmetric part of -D^1/2 J D^-1/2, the smallest
// above 1e-9 of the largest magnitude.
std::optional<double> denseSlowestRate(const DroopDynamics& dynamics, const std::vector<double>& state) {
  const std::size_t n = dynamics.numStates();
  if (n == 0) return std::nullopt;
  const JacobianPattern& pattern = dynamics.jacobianPattern();
  std::vector<double> values(pattern.column.size());
  dynamics.jacobianValues(state, values);
  std::vector<double> sym(n * n, 0.0);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t p = pattern.row_start[r]; p < pattern.row_start[r + 1]; ++p) {
      const std::size_t c = pattern.column[p];
      const double half = -0.5 * values[p] * std::sqrt(dynamics.dampingOf(r) / dynamics.dampingOf(c));
      sym[r * n + c] += half;
      sym[c * n + r] += half;
    }
  const std::vector<double> rates = jacobiEigenvalues(std::move(sym), n);
  double scale = 0.0;
  for (const double r : rates) scale = std::max(scale, std::abs(r));
  std::optional<double> slowest;
  for (const double r : rates)
    if (r > 1e-9 * scale && (!slowest || r < *slowest)) slowest = r;
  return slowest;
}

std::vector<double> stateAt(const DroopDynamics& dynamics, const std::vector<double>& bus_angles) {
  std::vector<double> state(dynamics.numStates());
  for (std::size_t s = 0; s < state.size(); ++s) state[s] = bus_angles[dynamics.busOf(s).value()];
  return state;
}

// The network with a conductance G = ratio * B on every line.
Network lossy(const Network& net, double ratio) {
  std::vector<Line> lines = net.lines();
  for (Line& line : lines) line.conductance = ratio * line.susceptance;
  return Network(net.name(), net.buses(), lines, net.scenarios());
}

void compareAtZeroAngles(const Network& net) {
  const DroopDynamics dynamics(net, {});
  const std::vector<double> zero(dynamics.numStates(), 0.0);
  const auto dense = denseSlowestRate(dynamics, zero);
  const auto sparse = slowestRate(dynamics, zero);
  REQUIRE(dense.has_value() == sparse.has_value());
  if (dense) CHECK(*sparse == Approx(*dense).epsilon(1e-9));
  const auto fastest = fastestSlowestDecayRate(net);
  REQUIRE(fastest.has_value() == dense.has_value());
  if (dense) CHECK(*fastest == Approx(*dense).epsilon(1e-9));
}

// Sparse vs dense at the plain-droop steady state of `x`; the dense rate when both were compared
// (no steady state, or no nonzero rate: nullopt).
std::optional<double> compareAtSteadyState(const Network& net, const Injections& x) {
  const Equilibrium eq = findEquilibrium(net, {}, x);
  if (!eq.converged()) return std::nullopt;
  DroopDynamics dynamics(net, {});
  dynamics.setInputs(x);
  const std::vector<double> state = stateAt(dynamics, eq.angles);
  const auto dense = denseSlowestRate(dynamics, state);
  const auto sparse = slowestRate(dynamics, state);
  REQUIRE(dense.has_value() == sparse.has_value());
  if (dense) CHECK(*sparse == Approx(*dense).epsilon(1e-9));
  return dense;
}

// At the plain-droop steady states of a few random points of the range (those that have one).
int compareAtSteadyStates(const Network& net, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  int compared = 0;
  for (int k = 0; k < 3; ++k) {
    const Injections x = randomInjections(net, rng);
    const std::optional<double> dense = compareAtSteadyState(net, x);
    if (!dense) continue;
    const auto through_equilibrium = slowestDecayRate(net, x);
    REQUIRE(through_equilibrium.has_value());
    CHECK(*through_equilibrium == Approx(*dense).epsilon(1e-9));
    ++compared;
  }
  return compared;
}

}  // namespace

TEST_CASE("the sparse slowest mode matches a dense eigen-decomposition on the examples", "[slowest_mode]") {
  for (const Network& net : {sixBusRadial(), gridTied3(), star6(), sixBusMeshed()}) {
    INFO(net.name());
    compareAtZeroAngles(net);
    compareAtZeroAngles(lossy(net, 0.3));
    for (const Scenario& scenario : net.scenarios())
      (void)compareAtSteadyState(net, inputsAt(scenario, net.numBuses(), scenario.duration));
  }
}

TEST_CASE("the sparse slowest mode matches a dense eigen-decomposition on random networks", "[slowest_mode]") {
  int steady_states = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    GeneratorOptions options;
    options.num_buses = 2 + static_cast<std::size_t>(seed * 7 % 60);
    options.extra_lines = seed % 3 == 0 ? 0 : options.num_buses / 3;
    options.with_infinite_bus = seed % 2 == 0;
    const Network net = randomNetwork(options, seed);
    INFO("seed " << seed << ", " << options.num_buses << " buses, " << net.numLines() << " lines");
    compareAtZeroAngles(net);
    compareAtZeroAngles(lossy(net, 0.1 * static_cast<double>(seed % 4)));
    steady_states += compareAtSteadyStates(net, seed);
  }
  CHECK(steady_states > 10);  // the steady-state comparison is not vacuous
}

TEST_CASE("the slowest mode of networks beyond the former dense limit of 400 states", "[slowest_mode]") {
  for (const bool grid : {false, true}) {
    GeneratorOptions options;
    options.num_buses = 450;
    options.extra_lines = 100;
    options.network_bus_fraction = 0.0;
    options.with_infinite_bus = grid;
    const Network net = randomNetwork(options, 42);
    INFO("infinite bus: " << grid);
    compareAtZeroAngles(net);
  }
}

TEST_CASE("the slowest mode of two buses is the closed form, and one bus has none", "[slowest_mode]") {
  // -D^-1 L on two inverter buses: the nonzero eigenvalue B (1/D1 + 1/D2), D = 2 and 4.
  const Network pair = cedplan::testing::twoInverters(0.0, 1.0);
  const auto rate = fastestSlowestDecayRate(pair);
  REQUIRE(rate.has_value());
  CHECK(*rate == Approx(3.0 * (0.5 + 0.25)).epsilon(1e-12));

  const Network single("single", {pair.bus(BusIndex{0})}, {}, {});
  CHECK_FALSE(fastestSlowestDecayRate(single).has_value());
}
