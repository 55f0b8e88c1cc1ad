#include "cedplan/simulation/slowest_mode.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "cedplan/simulation/equilibrium.hpp"

namespace cedplan {

namespace {

// Rates at or below this fraction of the spectral radius count as zero: the common rotation of
// a network without an infinite bus (and what rounding leaves of it).
constexpr double kZeroRateFraction = 1e-9;
// The wanted Ritz pair is accepted when its residual bound is below this fraction of its value:
// the symmetric operator then has an eigenvalue within that relative distance (Bauer-Fike).
constexpr double kRitzTolerance = 1e-11;
// ... or below this fraction of the operator's largest Ritz value: the rounding floor of the
// solves, below which no residual can fall.
constexpr double kRoundingFloor = 1e-13;
// The spectral radius only places the zero threshold: three digits are plenty.
constexpr double kRadiusTolerance = 1e-3;
// A Krylov space of this many vectors at most (memory: this many state vectors).
constexpr int kMaxLanczosSteps = 200;
constexpr int kMaxRadiusSteps = 60;
// The common rotation D^1/2 1 is deflated when the matrix maps it to this fraction of the radius.
constexpr double kNullVectorFraction = 1e-10;
// An LDL^T pivot smaller than this fraction of the shift means cancellation: the symmetric
// factorization (no pivoting) is then not trusted and the LU with partial pivoting is used.
constexpr double kSmallPivotFraction = 1e-3;

using Operator = std::function<void(const Eigen::VectorXd& in, Eigen::VectorXd& out)>;

enum class RitzTarget { LargestMagnitude, LargestPositive };

struct RitzEstimate {
  std::optional<double> value;  // empty: no Ritz value of the target's sign
  bool converged = false;
};

// A fixed, generic start vector: pseudo-random entries from a fixed seed (no global state; the
// same vector on every platform, since only the engine's raw output is used).
Eigen::VectorXd startVector(Eigen::Index n) {
  std::mt19937_64 engine(0x5eed);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = static_cast<double>(engine() >> 11) * 0x1p-53 - 0.5;
  return v;
}

// Lanczos with full reorthogonalization for one extreme eigenvalue of the symmetric operator
// `apply` on the orthogonal complement of the unit vector `deflated` (size 0: the whole space).
// The Ritz values never pass the extreme eigenvalues (Cauchy interlacing), and the residual
// |beta_k e_k^T y| bounds the distance of the wanted one to an eigenvalue.
RitzEstimate extremeEigenvalue(const Operator& apply, Eigen::Index n, const Eigen::VectorXd& deflated,
                               RitzTarget target, double tolerance, int max_steps) {
  const bool deflate = deflated.size() == n;
  const Eigen::Index dim = deflate ? n - 1 : n;
  RitzEstimate estimate;
  if (dim <= 0) return estimate;
  const auto project = [&](Eigen::VectorXd& v) {
    if (deflate) v -= deflated.dot(v) * deflated;
  };
  Eigen::VectorXd q = startVector(n);
  project(q);
  q.normalize();
  std::vector<Eigen::VectorXd> basis{q};
  std::vector<double> alpha;
  std::vector<double> beta;
  Eigen::VectorXd w(n);
  double running_scale = 0.0;  // largest |alpha|, beta so far: what "b ~ 0" is measured against
  const int steps = static_cast<int>(std::min<Eigen::Index>(dim, max_steps));
  for (int k = 0; k < steps; ++k) {
    apply(basis.back(), w);
    project(w);
    alpha.push_back(basis.back().dot(w));
    for (int pass = 0; pass < 2; ++pass)  // classical Gram-Schmidt twice: orthogonal to rounding
      for (const Eigen::VectorXd& v : basis) w -= v.dot(w) * v;
    project(w);
    const double b = w.norm();
    running_scale = std::max({running_scale, std::abs(alpha.back()), b});
    const bool last = k + 1 == steps;
    // The tridiagonal's eigenpairs cost O(k^3): look at them often early, then every 8 steps
    // (and at once when the space has become invariant).
    if (!last && k >= 24 && k % 8 != 0 && b > kRoundingFloor * running_scale) {
      beta.push_back(b);
      basis.push_back(w / b);
      continue;
    }
    const Eigen::Map<const Eigen::VectorXd> diagonal(alpha.data(), static_cast<Eigen::Index>(alpha.size()));
    const Eigen::Map<const Eigen::VectorXd> sub(beta.data(), static_cast<Eigen::Index>(beta.size()));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz;
    ritz.computeFromTridiagonal(diagonal, sub, Eigen::ComputeEigenvectors);
    const Eigen::VectorXd& theta = ritz.eigenvalues();  // ascending
    const Eigen::Index top = theta.size() - 1;
    const double scale = theta.cwiseAbs().maxCoeff();
    const Eigen::Index wanted =
        target == RitzTarget::LargestMagnitude && std::abs(theta[0]) > std::abs(theta[top]) ? 0 : top;
    const bool exists = target == RitzTarget::LargestMagnitude || theta[wanted] > 0.0;
    estimate.value = exists ? std::optional<double>(theta[wanted]) : std::nullopt;
    const double residual = std::abs(b * ritz.eigenvectors()(k, wanted));
    // An invariant subspace (b ~ 0) or the whole space: the Ritz values are eigenvalues.
    const bool exhausted = k + 1 == dim || b <= kRoundingFloor * scale;
    const bool small = exists && (residual <= tolerance * std::abs(theta[wanted]) || residual <= kRoundingFloor * scale);
    if (exhausted || small) {
      estimate.converged = true;
      return estimate;
    }
    if (last) break;
    beta.push_back(b);
    basis.push_back(w / b);
  }
  return estimate;
}

// Theorem 3.2's symmetric form: D^-1/2 L_W D^-1/2 = -D^1/2 J D^-1/2 with J the Jacobian of
// `dynamics` at `state`, symmetrized (its symmetric part when lossy lines make L_W non-symmetric).
Eigen::SparseMatrix<double> symmetricRates(const DroopDynamics& dynamics, std::span<const double> state) {
  const JacobianPattern& pattern = dynamics.jacobianPattern();
  std::vector<double> values(pattern.column.size());
  dynamics.jacobianValues(state, values);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(2 * values.size());
  const std::size_t n = dynamics.numStates();
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t p = pattern.row_start[r]; p < pattern.row_start[r + 1]; ++p) {
      const std::size_t c = pattern.column[p];
      const double half = -0.5 * values[p] * std::sqrt(dynamics.dampingOf(r) / dynamics.dampingOf(c));
      entries.emplace_back(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c), half);
      entries.emplace_back(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(r), half);
    }
  Eigen::SparseMatrix<double> rates(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  rates.setFromTriplets(entries.begin(), entries.end());
  return rates;
}

// x = (S - tau I)^-1 b. S - tau I is symmetric with all but the zero rates' eigenvalues
// positive, so LDL^T (AMD ordering) without pivoting is stable as long as no pivot cancels:
// the principal submatrices are grounded Laplacians, positive definite, and only the last
// pivots carry the -tau of the null space, of size >= tau. A pivot far below tau falls back to
// the LU with partial pivoting. The factorization is shared by the returned operator.
std::optional<Operator> shiftedInverse(const Eigen::SparseMatrix<double>& shifted, double shift) {
  using Ldlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>>;
  auto ldlt = std::make_shared<Ldlt>(shifted);
  if (ldlt->info() == Eigen::Success) {
    const Eigen::VectorXd pivots = ldlt->vectorD();
    if (pivots.allFinite() && pivots.cwiseAbs().minCoeff() >= kSmallPivotFraction * shift)
      return Operator([ldlt](const Eigen::VectorXd& in, Eigen::VectorXd& out) { out = ldlt->solve(in); });
  }
  using Lu = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;
  auto lu = std::make_shared<Lu>();
  lu->compute(shifted);
  if (lu->info() != Eigen::Success) return std::nullopt;
  return Operator([lu](const Eigen::VectorXd& in, Eigen::VectorXd& out) { out = lu->solve(in); });
}

std::vector<double> stateOf(const DroopDynamics& dynamics, const std::vector<double>& bus_angles) {
  std::vector<double> state(dynamics.numStates());
  for (std::size_t s = 0; s < state.size(); ++s) state[s] = bus_angles[dynamics.busOf(s).value()];
  return state;
}

}  // namespace

// Theorem 3.2: the slowest nonzero rate of -D^-1 L_W, as 1 / the largest eigenvalue of
// (S - tau I)^-1 with S the symmetric form and tau the zero threshold, by Lanczos.
std::optional<double> slowestRate(const DroopDynamics& dynamics, std::span<const double> state) {
  const auto n = static_cast<Eigen::Index>(dynamics.numStates());
  if (n == 0) return std::nullopt;
  const Eigen::SparseMatrix<double> rates = symmetricRates(dynamics, state);

  // The common rotation D^1/2 1 (a network without infinite bus, lossless lines) is an exact
  // null vector: Lanczos works on its complement.
  Eigen::VectorXd rotation(n);
  for (Eigen::Index s = 0; s < n; ++s) rotation[s] = std::sqrt(dynamics.dampingOf(static_cast<std::size_t>(s)));
  rotation.normalize();

  const Operator multiply = [&](const Eigen::VectorXd& in, Eigen::VectorXd& out) { out = rates * in; };
  const RitzEstimate radius =
      extremeEigenvalue(multiply, n, Eigen::VectorXd(), RitzTarget::LargestMagnitude, kRadiusTolerance, kMaxRadiusSteps);
  if (!radius.value || !(std::abs(*radius.value) > 0.0)) return std::nullopt;  // every rate is 0
  const double spectral_radius = std::abs(*radius.value);
  const bool rotation_is_null = (rates * rotation).norm() <= kNullVectorFraction * spectral_radius;
  const Eigen::VectorXd deflated = rotation_is_null ? rotation : Eigen::VectorXd();

  const double shift = kZeroRateFraction * spectral_radius;
  Eigen::SparseMatrix<double> shifted = rates;
  for (Eigen::Index s = 0; s < n; ++s) shifted.coeffRef(s, s) -= shift;
  const std::optional<Operator> solve = shiftedInverse(shifted, shift);
  if (!solve) return std::nullopt;  // a rate exactly at the threshold
  const RitzEstimate inverse =
      extremeEigenvalue(*solve, n, deflated, RitzTarget::LargestPositive, kRitzTolerance, kMaxLanczosSteps);
  if (!inverse.value) return std::nullopt;  // no rate above the threshold
  return shift + 1.0 / *inverse.value;
}

// Theorem 3.2: the slowest nonzero eigenvalue of -D^-1 L_W at the steady state
std::optional<double> slowestDecayRate(const Network& network, const Injections& inputs) {
  const ControlConfiguration droop;
  const Equilibrium eq = findEquilibrium(network, droop, inputs);
  if (!eq.converged()) return std::nullopt;
  DroopDynamics dynamics(network, droop);
  dynamics.setInputs(inputs);
  return slowestRate(dynamics, stateOf(dynamics, eq.angles));
}

// The same at zero line angles: L_W's weights B V V cos(theta) are largest there, so no state of
// the principal region decays faster (an upper bound on the rate, a lower bound on the time
// constant; no steady state needed).
std::optional<double> fastestSlowestDecayRate(const Network& network) {
  const ControlConfiguration droop;
  const DroopDynamics dynamics(network, droop);
  return slowestRate(dynamics, std::vector<double>(dynamics.numStates(), 0.0));
}

}  // namespace cedplan
