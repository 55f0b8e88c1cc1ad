// findEquilibrium solves the Newton systems of lossless plain droop by a sparse Cholesky
// factorization of the reduced symmetric Laplacian (the frequency unknown eliminated without an
// infinite bus), falling back to the sparse LU of the bordered system when that matrix is not
// positive definite; lossy and CED networks keep the LU. The paths must agree with each other and
// with a dense reference built here from the line data (weights B V V cos theta, the bordered
// system solved by a full-pivoting LU).
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

Injections scaledRandom(const Network& net, std::mt19937_64& rng, double scale) {
  Injections in = randomInjections(net, rng);
  for (double& p : in.pref) p *= scale;
  for (double& p : in.pload) p *= scale;
  return in;
}

Network withConductance(const Network& net, double g_over_b) {
  std::vector<Line> lines = net.lines();
  for (Line& l : lines) l.conductance = g_over_b * l.susceptance;
  return Network(net.name(), net.buses(), lines);
}

struct DenseReference {
  NewtonStep step;
  double smallest_eigenvalue = 0.0;  // of the reduced Laplacian (positive: positive definite)
  double largest_eigenvalue = 0.0;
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
  const auto N = static_cast<Eigen::Index>(n);
  Eigen::VectorXd r(N), d(N);
  for (std::size_t s = 0; s < n; ++s) {
    d[static_cast<Eigen::Index>(s)] = dynamics.dampingOf(s);
    r[static_cast<Eigen::Index>(s)] = dynamics.dampingOf(s) * (rate[s] - (free_frequency ? omega : 0.0));
  }
  Eigen::MatrixXd laplacian = Eigen::MatrixXd::Zero(N, N);
  for (const Line& line : net.lines()) {
    const double w = line.susceptance * net.bus(line.from).voltage * net.bus(line.to).voltage *
                     std::cos(angles[line.from.value()] - angles[line.to.value()]);
    const std::size_t i = dynamics.stateOf(line.from), j = dynamics.stateOf(line.to);
    const auto I = static_cast<Eigen::Index>(i), J = static_cast<Eigen::Index>(j);
    if (i != DroopDynamics::kNoState) laplacian(I, I) += w;
    if (j != DroopDynamics::kNoState) laplacian(J, J) += w;
    if (i != DroopDynamics::kNoState && j != DroopDynamics::kNoState) {
      laplacian(I, J) -= w;
      laplacian(J, I) -= w;
    }
  }
  // d r / d theta = -L; d r / d omega = -D; the reference state's angle is fixed without an
  // infinite bus.
  Eigen::MatrixXd jacobian(N, N);
  if (free_frequency) {
    jacobian.leftCols(N - 1) = -laplacian.rightCols(N - 1);
    jacobian.col(N - 1) = -d;
  } else {
    jacobian = -laplacian;
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(jacobian);
  REQUIRE(lu.isInvertible());
  const Eigen::VectorXd dx = lu.solve(-r);
  const Eigen::Index m = free_frequency ? N - 1 : N;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(laplacian.bottomRightCorner(m, m));
  DenseReference out;
  out.smallest_eigenvalue = spectrum.eigenvalues().minCoeff();
  out.largest_eigenvalue = spectrum.eigenvalues().maxCoeff();
  NewtonStep& step = out.step;
  step.solved = true;
  step.angles.assign(net.numBuses(), 0.0);
  const std::size_t offset = free_frequency ? 1 : 0;
  for (std::size_t s = offset; s < n; ++s)
    step.angles[dynamics.busOf(s).value()] = dx[static_cast<Eigen::Index>(s - offset)];
  if (free_frequency) step.frequency = dx[N - 1];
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
  REQUIRE(std::abs(reference.smallest_eigenvalue) > 1e-8 * reference.largest_eigenvalue);
  CHECK(chol.cholesky == (reference.smallest_eigenvalue > 0.0));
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
  for (const bool infinite : {false, true})
    for (const std::size_t buses : {10u, 60u, 250u})
      for (std::uint64_t seed = 1; seed <= 2; ++seed) {
        const Network net = randomNetwork({buses, buses / 3, 0.2, infinite}, 7 * buses + seed);
        INFO("buses " << buses << ", seed " << seed << ", infinite bus " << infinite);
        std::mt19937_64 rng(seed + 40);
        const Injections in = scaledRandom(net, rng, 0.3);
        const Equilibrium chol = findEquilibrium(net, {}, in);
        const Equilibrium lu = findEquilibrium(net, {}, in, NewtonFactorization::SparseLU);
        REQUIRE(chol.converged());
        REQUIRE(lu.converged());
        CHECK(chol.cholesky_solves > 0);
        CHECK(chol.lu_solves == 0);
        CHECK(lu.cholesky_solves == 0);
        CHECK(lu.lu_solves > 0);
        CHECK(chol.residual < 1e-11);
        CHECK(chol.frequency == Approx(lu.frequency).margin(1e-11));
        for (std::size_t b = 0; b < net.numBuses(); ++b) CHECK(chol.angles[b] == Approx(lu.angles[b]).margin(1e-11));
      }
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
