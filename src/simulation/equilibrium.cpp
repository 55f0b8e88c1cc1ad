#include "cedplan/simulation/equilibrium.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/tolerances.hpp"

namespace cedplan {

namespace tol = simulation_tolerance;

namespace {

// Unknowns: every state angle but the reference, plus the common frequency when there is no
// infinite bus (then the reference state's angle is fixed at 0). Equations: the power mismatch
// D_s (rate_s - omega) of every state.
class EquilibriumEquations {
 public:
  explicit EquilibriumEquations(DroopDynamics& dynamics)
      : dynamics_(dynamics),
        n_(dynamics.numStates()),
        free_frequency_(!dynamics.network().infiniteBus().has_value()),
        state_(n_, 0.0),
        rate_(n_, 0.0),
        jac_values_(dynamics.jacobianPattern().column.size(), 0.0) {}

  [[nodiscard]] std::size_t size() const { return n_; }

  // Unknown vector x -> state angles and frequency.
  void unpack(const Eigen::VectorXd& x, double& omega) {
    if (free_frequency_) {
      state_[0] = 0.0;
      for (std::size_t s = 1; s < n_; ++s) state_[s] = x[static_cast<Eigen::Index>(s - 1)];
      omega = x[static_cast<Eigen::Index>(n_ - 1)];
    } else {
      for (std::size_t s = 0; s < n_; ++s) state_[s] = x[static_cast<Eigen::Index>(s)];
      omega = 0.0;
    }
  }

  Eigen::VectorXd residual(const Eigen::VectorXd& x) {
    double omega = 0.0;
    unpack(x, omega);
    dynamics_.derivative(state_, rate_);
    Eigen::VectorXd r(static_cast<Eigen::Index>(n_));
    for (std::size_t s = 0; s < n_; ++s)
      r[static_cast<Eigen::Index>(s)] = dynamics_.dampingOf(s) * (rate_[s] - omega);
    return r;
  }

  // The Jacobian of the mismatch on the network's line pattern (plus the frequency column when
  // it is free), in compressed-column form for the sparse LU (no dense n x n matrix).
  const Eigen::SparseMatrix<double>& jacobian(const Eigen::VectorXd& x) {
    double omega = 0.0;
    unpack(x, omega);
    dynamics_.jacobianValues(state_, jac_values_);
    const JacobianPattern& p = dynamics_.jacobianPattern();
    const std::size_t offset = free_frequency_ ? 1 : 0;
    triplets_.clear();
    for (std::size_t row = 0; row < n_; ++row) {
      const double d = dynamics_.dampingOf(row);
      const auto r = static_cast<Eigen::Index>(row);
      for (std::size_t k = p.row_start[row]; k < p.row_start[row + 1]; ++k) {
        const std::size_t col = p.column[k];
        if (free_frequency_ && col == 0) continue;  // reference angle is fixed
        triplets_.emplace_back(r, static_cast<Eigen::Index>(col - offset), d * jac_values_[k]);
      }
      if (free_frequency_) triplets_.emplace_back(r, static_cast<Eigen::Index>(n_ - 1), -d);
    }
    jacobian_.resize(static_cast<Eigen::Index>(n_), static_cast<Eigen::Index>(n_));
    jacobian_.setFromTriplets(triplets_.begin(), triplets_.end());
    return jacobian_;
  }

  // Lossless plain droop (dynamics.symmetricWhenScaled()): A = -diag(D) d rate / d theta on the
  // unknown angles, the weighted Laplacian of the network (weights C cos theta) with the infinite
  // bus's row and column, or else the reference state's, removed; its lower triangle, on a
  // pattern built once (only the values change between calls).
  const Eigen::SparseMatrix<double>& reducedLaplacian(const Eigen::VectorXd& x) {
    double omega = 0.0;
    unpack(x, omega);
    dynamics_.jacobianValues(state_, jac_values_);
    const JacobianPattern& p = dynamics_.jacobianPattern();
    if (laplacian_slot_.empty()) buildLaplacianPattern();
    double* values = laplacian_.valuePtr();
    for (std::size_t row = 0; row < n_; ++row) {
      const double d = dynamics_.dampingOf(row);
      for (std::size_t k = p.row_start[row]; k < p.row_start[row + 1]; ++k)
        if (laplacian_slot_[k] != kNoSlot) values[laplacian_slot_[k]] = -d * jac_values_[k];
    }
    return laplacian_;
  }

  [[nodiscard]] bool freeFrequency() const { return free_frequency_; }
  [[nodiscard]] double damping(std::size_t s) const { return dynamics_.dampingOf(s); }
  [[nodiscard]] const std::vector<double>& state() const { return state_; }

 private:
  static constexpr std::size_t kNoSlot = std::numeric_limits<std::size_t>::max();

  // laplacian_slot_[k]: where CSR entry k of the Jacobian pattern goes in laplacian_'s values.
  // Each kept entry is first stored as the value k + 1 (exact in a double), then read back.
  void buildLaplacianPattern() {
    const JacobianPattern& p = dynamics_.jacobianPattern();
    const std::size_t offset = free_frequency_ ? 1 : 0;
    std::vector<Eigen::Triplet<double>> entries;
    for (std::size_t row = offset; row < n_; ++row)
      for (std::size_t k = p.row_start[row]; k < p.row_start[row + 1]; ++k) {
        const std::size_t col = p.column[k];
        if (col < offset || col > row) continue;  // the reference, or the upper triangle
        entries.emplace_back(static_cast<Eigen::Index>(row - offset), static_cast<Eigen::Index>(col - offset),
                             static_cast<double>(k + 1));
      }
    const auto m = static_cast<Eigen::Index>(n_ - offset);
    laplacian_.resize(m, m);
    laplacian_.setFromTriplets(entries.begin(), entries.end());  // the CSR pattern has no duplicates
    laplacian_slot_.assign(p.column.size(), kNoSlot);
    for (Eigen::Index j = 0; j < laplacian_.nonZeros(); ++j)
      laplacian_slot_[static_cast<std::size_t>(laplacian_.valuePtr()[j]) - 1] = static_cast<std::size_t>(j);
  }

  DroopDynamics& dynamics_;
  std::size_t n_;
  bool free_frequency_;
  std::vector<double> state_;
  std::vector<double> rate_;
  std::vector<double> jac_values_;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SparseMatrix<double> jacobian_;
  std::vector<std::size_t> laplacian_slot_;
  Eigen::SparseMatrix<double> laplacian_;
};

// The Newton systems J dx = -r of one solve, J = d r / dx. The patterns are the same at every
// iteration: each factorization's ordering is computed once, when first used.
//
// Lossless plain droop: r_s = D_s (rate_s - omega) gives d r / d theta = -A with A (above)
// symmetric, and d r / d omega = -D (the damping vector). With an infinite bus there is no
// frequency unknown and the system is A dtheta = r, A the Laplacian grounded at the infinite
// bus. Without one, write L for the full n x n Laplacian, dtheta_0 = 0 for the fixed reference:
// the system is L dtheta + D domega = r. Every column of L sums to 0 (1^T L = 0: each line adds
// w to two diagonal entries and -w to the two off-diagonal ones), so summing the n rows gives
// domega = 1^T r / 1^T D (1^T D > 0), and rows 1..n-1 give A dtheta' = r' - D' domega with
// A = L without row and column 0. Conversely such a (dtheta', domega) satisfies row 0 too, since
// row 0's residual is minus the sum of the others' plus 1^T (L dtheta + D domega - r) = 0. So the
// bordered system has exactly the solutions of the reduced one, whenever A is nonsingular.
// A = B W B^T, B the incidence of the lines with the reference's (or infinite bus's) row
// removed, which has full row rank on a connected network: A is positive definite when every
// weight C cos(theta) is positive (the principal region, Def. 3.8). Outside it A may be
// indefinite; the Cholesky factorization then reports failure and the LU of the bordered system
// (the general path, also for lossy and CED networks) solves it.
class NewtonSystem {
 public:
  NewtonSystem(EquilibriumEquations& eq, bool symmetric) : eq_(eq), symmetric_(symmetric) {}

  // dx, or false when neither factorization gives a finite step.
  [[nodiscard]] bool solve(const Eigen::VectorXd& x, const Eigen::VectorXd& r, Eigen::VectorXd& dx) {
    last_cholesky_ = symmetric_ && solveCholesky(x, r, dx);
    if (last_cholesky_) {
      ++cholesky_solves_;
      return true;
    }
    ++lu_solves_;
    return solveLu(x, r, dx);
  }

  [[nodiscard]] bool lastCholesky() const { return last_cholesky_; }
  [[nodiscard]] int choleskySolves() const { return cholesky_solves_; }
  [[nodiscard]] int luSolves() const { return lu_solves_; }

 private:
  bool solveCholesky(const Eigen::VectorXd& x, const Eigen::VectorXd& r, Eigen::VectorXd& dx) {
    const Eigen::SparseMatrix<double>& a = eq_.reducedLaplacian(x);
    const Eigen::Index n = r.size();
    dx.resize(n);
    Eigen::VectorXd rhs = r;
    if (eq_.freeFrequency()) {
      double damping_sum = 0.0;
      for (Eigen::Index s = 0; s < n; ++s) damping_sum += eq_.damping(static_cast<std::size_t>(s));
      const double domega = r.sum() / damping_sum;
      for (Eigen::Index s = 0; s < n; ++s) rhs[s] -= eq_.damping(static_cast<std::size_t>(s)) * domega;
      rhs = rhs.tail(n - 1).eval();
      dx[n - 1] = domega;
    }
    if (a.rows() > 0) {
      if (!cholesky_analysed_) {
        cholesky_.analyzePattern(a);
        cholesky_analysed_ = true;
      }
      cholesky_.factorize(a);
      if (cholesky_.info() != Eigen::Success) return false;  // not positive definite
      dx.head(a.rows()) = cholesky_.solve(rhs);
      if (cholesky_.info() != Eigen::Success) return false;
    }
    return dx.allFinite();
  }

  bool solveLu(const Eigen::VectorXd& x, const Eigen::VectorXd& r, Eigen::VectorXd& dx) {
    const Eigen::SparseMatrix<double>& jacobian = eq_.jacobian(x);
    if (!lu_analysed_) {
      lu_.analyzePattern(jacobian);
      lu_analysed_ = true;
    }
    lu_.factorize(jacobian);
    if (lu_.info() != Eigen::Success) return false;  // singular Jacobian: no Newton step
    dx = lu_.solve(-r);
    return lu_.info() == Eigen::Success && dx.allFinite();
  }

  EquilibriumEquations& eq_;
  bool symmetric_;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> cholesky_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu_;
  bool cholesky_analysed_ = false;
  bool lu_analysed_ = false;
  bool last_cholesky_ = false;
  int cholesky_solves_ = 0;
  int lu_solves_ = 0;
};

struct NewtonOutcome {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;
  int cholesky_solves = 0;
  int lu_solves = 0;
};

// Damped Newton on the mismatch with a backtracking line search on its 2-norm.
NewtonOutcome solveNewton(EquilibriumEquations& eq, Eigen::VectorXd& x, bool symmetric) {
  NewtonOutcome out;
  NewtonSystem system(eq, symmetric);
  const auto counted = [&]() -> NewtonOutcome& {
    out.cholesky_solves = system.choleskySolves();
    out.lu_solves = system.luSolves();
    return out;
  };
  Eigen::VectorXd r = eq.residual(x);
  Eigen::VectorXd dx;
  for (; out.iterations < tol::kNewtonMaxIterations; ++out.iterations) {
    out.residual = r.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(out.residual)) return counted();
    if (out.residual < tol::kEquilibriumMismatch) {
      out.converged = true;
      return counted();
    }
    if (!system.solve(x, r, dx)) return counted();
    const double norm = r.norm();
    double step = 1.0;
    bool accepted = false;
    while (step >= tol::kNewtonMinStepLength) {
      const Eigen::VectorXd trial = x + step * dx;
      const Eigen::VectorXd r_trial = eq.residual(trial);
      if (r_trial.allFinite() && r_trial.norm() <= (1.0 - 1e-4 * step) * norm) {
        x = trial;
        r = r_trial;
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) return counted();
  }
  out.residual = r.lpNorm<Eigen::Infinity>();
  out.converged = out.residual < tol::kEquilibriumMismatch;
  return counted();
}

Injections scaled(const Injections& inputs, double factor) {
  Injections s = inputs;
  for (double& v : s.pref) v *= factor;
  for (double& v : s.pload) v *= factor;
  return s;
}

}  // namespace

Equilibrium findEquilibrium(const Network& network, const ControlConfiguration& control,
                            const Injections& inputs, NewtonFactorization factorization) {
  Equilibrium result;
  DroopDynamics dynamics(network, control);
  EquilibriumEquations eq(dynamics);
  const bool symmetric = factorization == NewtonFactorization::Automatic && dynamics.symmetricWhenScaled();
  const auto count = [&](const NewtonOutcome& o) {
    result.iterations += o.iterations;
    result.cholesky_solves += o.cholesky_solves;
    result.lu_solves += o.lu_solves;
  };
  const Eigen::Index n = static_cast<Eigen::Index>(eq.size());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);

  // Largest |theta| over the lines at x, and where.
  const auto worstAngle = [&](const Eigen::VectorXd& at) {
    (void)eq.residual(at);  // unpacks `at` into the state
    std::pair<double, std::size_t> worst{0.0, 0};
    for (std::size_t l = 0; l < network.numLines(); ++l) {
      const double theta = std::abs(dynamics.lineAngle(LineIndex{l}, eq.state()));
      if (theta > worst.first) worst = {theta, l};
    }
    return worst;
  };
  const auto principal = [&](const NewtonOutcome& o, const Eigen::VectorXd& at) {
    return o.converged && worstAngle(at).first < tol::kPrincipalAngle;
  };

  // Flat start: the first full Newton step is the DC (linearized) solution.
  dynamics.setInputs(inputs);
  NewtonOutcome outcome = solveNewton(eq, x, symmetric);
  count(outcome);
  if (!principal(outcome, x)) {
    // Continuation: follow the principal solution branch as the injections grow from 0 to their
    // values (the DC start can land on another branch when a CED gain bends the flow curve).
    x.setZero();
    double fraction = 0.0;
    double step = 0.25;
    while (fraction < 1.0 && step >= tol::kContinuationMinStep) {
      const double target = std::min(1.0, fraction + step);
      Eigen::VectorXd trial = x;
      dynamics.setInputs(scaled(inputs, target));
      const NewtonOutcome stage = solveNewton(eq, trial, symmetric);
      count(stage);
      if (principal(stage, trial)) {
        x = trial;
        fraction = target;
        step = std::min(2.0 * step, 0.25);
      } else {
        step *= 0.5;
      }
    }
    dynamics.setInputs(inputs);
    outcome = solveNewton(eq, x, symmetric);
    count(outcome);
  }
  const Eigen::VectorXd r = eq.residual(x);
  double omega = 0.0;
  eq.unpack(x, omega);
  result.residual = r.lpNorm<Eigen::Infinity>();
  result.frequency = omega;
  result.angles.assign(network.numBuses(), 0.0);
  for (std::size_t s = 0; s < dynamics.numStates(); ++s) result.angles[dynamics.busOf(s).value()] = eq.state()[s];

  std::ostringstream msg;
  if (!outcome.converged || !std::isfinite(result.residual)) {
    result.status = EquilibriumStatus::NoConvergence;
    msg << "Newton did not converge after " << result.iterations
        << " iterations (damped, with continuation); max power mismatch " << result.residual << " p.u.";
    result.message = msg.str();
    return result;
  }
  const auto [worst, worst_line] = worstAngle(x);
  if (worst >= tol::kPrincipalAngle) {
    result.status = EquilibriumStatus::OutsidePrincipalRegion;
    msg << "the equilibrium found has |theta| = " << worst << " rad >= pi/2 on line "
        << network.line(LineIndex{worst_line}).id << " (outside the principal region)";
    result.message = msg.str();
    return result;
  }
  result.status = EquilibriumStatus::Converged;
  msg << "converged in " << result.iterations << " iterations, max power mismatch " << result.residual
      << " p.u.";
  result.message = msg.str();
  return result;
}

NewtonStep equilibriumNewtonStep(const Network& network, const ControlConfiguration& control,
                                 const Injections& inputs, std::span<const double> angles, double frequency,
                                 NewtonFactorization factorization) {
  DroopDynamics dynamics(network, control);
  dynamics.setInputs(inputs);
  EquilibriumEquations eq(dynamics);
  const std::size_t n = dynamics.numStates();
  const std::size_t offset = eq.freeFrequency() ? 1 : 0;
  // The unknowns relative to the reference state's angle (the mismatch sees differences only).
  const double reference = offset == 1 ? angles[dynamics.busOf(0).value()] : 0.0;
  Eigen::VectorXd x(static_cast<Eigen::Index>(n));
  for (std::size_t s = offset; s < n; ++s)
    x[static_cast<Eigen::Index>(s - offset)] = angles[dynamics.busOf(s).value()] - reference;
  if (offset == 1) x[static_cast<Eigen::Index>(n - 1)] = frequency;
  NewtonSystem system(eq, factorization == NewtonFactorization::Automatic && dynamics.symmetricWhenScaled());
  NewtonStep step;
  Eigen::VectorXd dx;
  step.solved = system.solve(x, eq.residual(x), dx);
  step.cholesky = system.lastCholesky();
  step.angles.assign(network.numBuses(), 0.0);
  if (!step.solved) return step;
  for (std::size_t s = offset; s < n; ++s)
    step.angles[dynamics.busOf(s).value()] = dx[static_cast<Eigen::Index>(s - offset)];
  if (offset == 1) step.frequency = dx[static_cast<Eigen::Index>(n - 1)];
  return step;
}

}  // namespace cedplan
