// findEquilibrium solves the Newton systems of lossless plain droop by a sparse Cholesky
// factorization of the reduced symmetric Laplacian (the frequency unknown eliminated without an
// infinite bus), falling back to the sparse LU of the bordered system when that matrix is not
// positive definite; lossy and CED networks keep the LU. The paths must agree with each other and
// with a dense reference built here from the line data (weights B V V cos theta, the bordered
// system solved by Gaussian elimination with partial pivoting; positive definiteness decided by
// the pivots of a dense Cholesky factorization).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "simulation_fixtures.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {



using Dense = std::vector<std::vector<double>>;

// x with a x = b, Gaussian elimination with partial pivoting; empty if a pivot is exactly 0.
std::vector<double> denseSolve(Dense a, std::vector<double> b) {
  const std::size_t n = b.size();
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < n; ++i)
      if (std::abs(a[i][k]) > std::abs(a[p][k])) p = i;
    if (a[p][k] == 0.0) return {};
    std::swap(a[p], a[k]);
    std::swap(b[p], b[k]);
    for (std::size_t i = k + 1; i < n; ++i) {
      const double f = a[i][k] / a[k][k];
      for (std::size_t j = k; j < n; ++j) a[i][j] -= f * a[k][j];
      b[i] -= f * b[k];
    }
  }
  std::vector<double> x(n, 0.0);
  for (std::size_t k = n; k-- > 0;) {
    double v = b[k];
    for (std::size_t j = k + 1; j < n; ++j) v -= a[k][j] * x[j];
    x[k] = v / a[k][k];
  }
  return x;
}

// The smallest pivot of a dense Cholesky (LDL^T without pivoting) of the symmetric a, relative to
// its largest diagonal entry: positive for all pivots (a positive definite, Sylvester), else the
// first non-positive one.
double smallestCholeskyPivot(Dense a) {
  const std::size_t n = a.size();
  double scale = 0.0;
  for (std::size_t k = 0; k < n; ++k) scale = std::max(scale, std::abs(a[k][k]));
  double smallest = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double pivot = a[k][k];
    smallest = std::min(smallest, pivot / scale);
    if (pivot <= 0.0) return smallest;
    for (std::size_t i = k + 1; i < n; ++i) {
      const double f = a[i][k] / pivot;
      for (std::size_t j = k + 1; j < n; ++j) a[i][j] -= f * a[k][j];
    }
  }
  return smallest;
}

struct DenseReference {
  NewtonStep step;
  double smallest_pivot = 0.0;  // of the reduced Laplacian, relative (positive: positive definite)
};

// The Newton step of the mismatch D_s (rate_s - omega) at (angles, omega), from a dense bordered
// Jacobian assembled from the lines' own data (not from DroopDynamics' Jacobian).
DenseReference denseStep(const Network& net, const Injections& in, const std::vector<double>& angles, double omega) {
  DroopDynamics dynamics(net, {});
  dynamics.setInputs(in);
  const std::size_t n = dynamics.numStates();
  const bool free_frequency = !net.infiniteBus().has_value();
  std::vector<double> state(n), rate(n);
  for (std::size_t s = 0; s < n; ++s) state[s] = angles[dynamics.busOf(s).value()];
  dynamics.derivative(state, rate);
  std::vector<double> r(n), d(n);
  for (std::size_t s = 0; s < n; ++s) {
    d[s] = dynamics.dampingOf(s);
    r[s] = d[s] * (rate[s] - (free_frequency ? omega : 0.0));
  }
  Dense laplacian(n, std::vector<double>(n, 0.0));
  for (const Line& line : net.lines()) {
    const double w = line.susceptance * net.bus(line.from).voltage * net.bus(line.to).voltage *
                     std::cos(angles[line.from.value()] - angles[line.to.value()]);
    const std::size_t i = dynamics.stateOf(line.from), j = dynamics.stateOf(line.to);
    if (i != DroopDynamics::kNoState) laplacian[i][i] += w;
    if (j != DroopDynamics::kNoState) laplacian[j][j] += w;
    if (i != DroopDynamics::kNoState && j != DroopDynamics::kNoState) {
      laplacian[i][j] -= w;
      laplacian[j][i] -= w;
    }
  }
  // d r / d theta = -L and d r / d omega = -D; without an infinite bus the reference state's
  // angle (state 0) is fixed and omega is the last unknown. Newton: J dx = -r.
  const std::size_t offset = free_frequency ? 1 : 0;
  Dense jacobian(n, std::vector<double>(n, 0.0));
  std::vector<double> minus_r(n);
  for (std::size_t s = 0; s < n; ++s) {
    for (std::size_t c = offset; c < n; ++c) jacobian[s][c - offset] = -laplacian[s][c];
    if (free_frequency) jacobian[s][n - 1] = -d[s];
    minus_r[s] = -r[s];
  }
  const std::vector<double> dx = denseSolve(jacobian, minus_r);
  REQUIRE(dx.size() == n);
  Dense reduced(n - offset);
  for (std::size_t s = offset; s < n; ++s)
    reduced[s - offset].assign(laplacian[s].begin() + static_cast<std::ptrdiff_t>(offset), laplacian[s].end());
  DenseReference out;
  out.smallest_pivot = smallestCholeskyPivot(reduced);
  NewtonStep& step = out.step;
  step.solved = true;
  step.angles.assign(net.numBuses(), 0.0);
  for (std::size_t s = offset; s < n; ++s) step.angles[dynamics.busOf(s).value()] = dx[s - offset];
  if (free_frequency) step.frequency = dx[n - 1];
  return out;
}

double maxDifference(const NewtonStep& a, const NewtonStep& b) {
  double worst = std::abs(a.frequency - b.frequency);
  for (std::size_t k = 0; k < a.angles.size(); ++k) worst = std::max(worst, std::abs(a.angles[k] - b.angles[k]));
  return worst;
}

double maxMagnitude(const NewtonStep& a) {
  double worst = std::abs(a.frequency);
  for (const double v : a.angles) worst = std::max(worst, std::abs(v));
  return worst;
}

// The three steps at one state agree to `relative` of the step's size, and the automatic path used
// the Cholesky factorization exactly when the reduced Laplacian is positive definite. Returns
// whether it was.
bool checkSteps(const Network& net, const Injections& in, const std::vector<double>& angles, double omega,
                double relative) {
  const NewtonStep chol = equilibriumNewtonStep(net, {}, in, angles, omega, NewtonFactorization::Automatic);
  const NewtonStep lu = equilibriumNewtonStep(net, {}, in, angles, omega, NewtonFactorization::SparseLU);
  const DenseReference reference = denseStep(net, in, angles, omega);
  const NewtonStep& dense = reference.step;
  REQUIRE(chol.solved);
  REQUIRE(lu.solved);
  // Not a near-singular case, where rounding could decide either way.
  REQUIRE(std::abs(reference.smallest_pivot) > 1e-8);
  CHECK(chol.cholesky == (reference.smallest_pivot > 0.0));
  CHECK_FALSE(lu.cholesky);
  const double size = maxMagnitude(dense);
  REQUIRE(size > 0.0);
  CHECK(maxDifference(chol, dense) <= relative * size);
  CHECK(maxDifference(lu, dense) <= relative * size);
  CHECK(maxDifference(chol, lu) <= relative * size);
  return chol.cholesky;
}

// Independent random angles in [-spread, spread] at the non-infinite buses.
std::vector<double> randomAngles(const Network& net, std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> unit(-spread, spread);
  std::vector<double> angles(net.numBuses(), 0.0);
  for (std::size_t b = 0; b < net.numBuses(); ++b)
    if (net.bus(BusIndex{b}).kind != BusKind::Infinite) angles[b] = unit(rng);
  return angles;
}

}  // namespace

TEST_CASE("Cholesky and SparseLU Newton steps match a dense reference on random lossless meshes",
          "[equilibrium][cholesky]") {
  // Angles within +-0.3 rad keep every line angle below 0.6 < pi/2: every weight is positive, so
  // the reduced Laplacian is positive definite and the Cholesky path must be taken. The systems'
  // condition numbers are below ~1e4 here: 1e-10 of the step leaves a margin of 1e2 over rounding.
  int cases = 0;
  for (const bool infinite : {false, true})
    for (const std::size_t buses : {6u, 15u, 40u})
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const Network net = randomNetwork({buses, buses / 2, 0.2, infinite}, 100 * buses + seed);
        INFO("buses " << buses << ", seed " << seed << ", infinite bus " << infinite);
        REQUIRE(net.isLossless());
        std::mt19937_64 rng(seed);
        const Injections in = scaledRandom(net, rng, 0.3);
        CHECK(checkSteps(net, in, std::vector<double>(net.numBuses(), 0.0), 0.0, 1e-10));  // flat start
        CHECK(checkSteps(net, in, randomAngles(net, rng, 0.3), 0.05, 1e-10));
        ++cases;
      }
  CHECK(cases == 18);
}

TEST_CASE("a Newton step at |theta| > pi/2 on a radial network falls back to the LU", "[equilibrium][cholesky]") {
  // On a tree the reduced Laplacian is B W B^T with B square and nonsingular, so it has as many
  // negative eigenvalues as negative weights: one leaf line at 2 rad (cos 2 < 0) makes it
  // indefinite, the Cholesky factorization must fail and the LU give the dense reference's step.
  for (const bool infinite : {false, true})
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const Network net = randomNetwork({20, 0, 0.2, infinite}, 500 + seed);
      INFO("seed " << seed << ", infinite bus " << infinite);
      std::size_t leaf = 1;
      while (net.incident(BusIndex{leaf}).size() != 1) ++leaf;
      std::mt19937_64 rng(seed);
      const Injections in = scaledRandom(net, rng, 0.3);
      std::vector<double> angles = randomAngles(net, rng, 0.1);
      const Line& line = net.line(net.incident(BusIndex{leaf}).front().line);
      const BusIndex other = line.from.value() == leaf ? line.to : line.from;
      angles[leaf] = angles[other.value()] + 2.0;
      CHECK_FALSE(checkSteps(net, in, angles, 0.0, 1e-10));
    }
}

TEST_CASE("Newton steps at angles beyond pi/2 on meshes take the Cholesky path exactly when it applies",
          "[equilibrium][cholesky]") {
  // Random angles within +-1.2 rad put some line angles past pi/2: negative weights, which leave
  // the reduced Laplacian positive definite in some states (strong parallel paths) and not in
  // others. Either way the step is the dense reference's; both kinds must occur among the cases.
  int cholesky = 0, fallback = 0;
  for (const bool infinite : {false, true})
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const Network net = randomNetwork({25, 25, 0.2, infinite}, 900 + seed);
      INFO("seed " << seed << ", infinite bus " << infinite);
      std::mt19937_64 rng(seed);
      const Injections in = scaledRandom(net, rng, 0.3);
      const std::vector<double> angles = randomAngles(net, rng, seed % 2 == 0 ? 1.2 : 0.7);
      (checkSteps(net, in, angles, 0.01, 1e-8) ? cholesky : fallback) += 1;
    }
  CHECK(cholesky > 0);
  CHECK(fallback > 0);
}

TEST_CASE("findEquilibrium finds the same equilibria by the Cholesky and the SparseLU path", "[equilibrium][cholesky]") {
  // Both converge to a mismatch below 1e-11 p.u. by quadratic Newton steps; the equilibria agree
  // to 1e-11 rad and 1e-11 rad/s (the last step's rounding, times the systems' condition).
  int converged = 0, fallbacks = 0;
  for (const bool infinite : {false, true})
    for (const std::size_t buses : {10u, 60u, 250u})
      for (std::uint64_t seed = 1; seed <= 2; ++seed) {
        const Network net = randomNetwork({buses, buses / 3, 0.2, infinite}, 7 * buses + seed);
        INFO("buses " << buses << ", seed " << seed << ", infinite bus " << infinite);
        std::mt19937_64 rng(seed + 40);
        const Injections in = scaledRandom(net, rng, 0.3);
        const Equilibrium chol = findEquilibrium(net, {}, in);
        const Equilibrium lu = findEquilibrium(net, {}, in, NewtonFactorization::SparseLU);
        INFO(chol.message << " / " << lu.message);
        // Some random load patterns have no equilibrium (Theorem 3.1): both paths must say so.
        // Their Newton iterates leave the principal region, where the automatic path falls back.
        CHECK(chol.status == lu.status);
        CHECK(chol.cholesky_solves > 0);
        CHECK(lu.cholesky_solves == 0);
        CHECK(lu.lu_solves > 0);
        if (!chol.converged() || !lu.converged()) {
          fallbacks += chol.lu_solves > 0 ? 1 : 0;
          continue;
        }
        ++converged;
        CHECK(chol.lu_solves == 0);  // every iterate inside the principal region here
        CHECK(chol.residual < 1e-11);
        CHECK(chol.frequency == Approx(lu.frequency).margin(1e-11));
        for (std::size_t b = 0; b < net.numBuses(); ++b) CHECK(chol.angles[b] == Approx(lu.angles[b]).margin(1e-11));
      }
  CHECK(converged == 9);  // of 12: the other three have no equilibrium
  CHECK(fallbacks == 3);
}

TEST_CASE("findEquilibrium keeps the LU for a lossy network", "[equilibrium][cholesky]") {
  const Network net = withConductance(randomNetwork({40, 15, 0.2, false}, 9), 0.05);
  REQUIRE_FALSE(net.isLossless());
  std::mt19937_64 rng(9);
  const Equilibrium eq = findEquilibrium(net, {}, scaledRandom(net, rng, 0.3));
  REQUIRE(eq.converged());
  CHECK(eq.cholesky_solves == 0);
  CHECK(eq.lu_solves > 0);
}
