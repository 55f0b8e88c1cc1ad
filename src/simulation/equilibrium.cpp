#include "cedplan/simulation/equilibrium.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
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

  [[nodiscard]] const std::vector<double>& state() const { return state_; }

 private:
  DroopDynamics& dynamics_;
  std::size_t n_;
  bool free_frequency_;
  std::vector<double> state_;
  std::vector<double> rate_;
  std::vector<double> jac_values_;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SparseMatrix<double> jacobian_;
};

struct NewtonOutcome {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;
};

// Damped Newton on the mismatch with a backtracking line search on its 2-norm.
NewtonOutcome solveNewton(EquilibriumEquations& eq, Eigen::VectorXd& x) {
  NewtonOutcome out;
  Eigen::VectorXd r = eq.residual(x);
  // The pattern is the same at every iteration: its column ordering is computed once.
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  bool analyzed = false;
  for (; out.iterations < tol::kNewtonMaxIterations; ++out.iterations) {
    out.residual = r.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(out.residual)) return out;
    if (out.residual < tol::kEquilibriumMismatch) {
      out.converged = true;
      return out;
    }
    const Eigen::SparseMatrix<double>& jacobian = eq.jacobian(x);
    if (!analyzed) {
      lu.analyzePattern(jacobian);
      analyzed = true;
    }
    lu.factorize(jacobian);
    if (lu.info() != Eigen::Success) return out;  // singular Jacobian: no Newton step
    const Eigen::VectorXd dx = lu.solve(-r);
    if (lu.info() != Eigen::Success || !dx.allFinite()) return out;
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
    if (!accepted) return out;
  }
  out.residual = r.lpNorm<Eigen::Infinity>();
  out.converged = out.residual < tol::kEquilibriumMismatch;
  return out;
}

Injections scaled(const Injections& inputs, double factor) {
  Injections s = inputs;
  for (double& v : s.pref) v *= factor;
  for (double& v : s.pload) v *= factor;
  return s;
}

}  // namespace

Equilibrium findEquilibrium(const Network& network, const ControlConfiguration& control,
                            const Injections& inputs) {
  Equilibrium result;
  DroopDynamics dynamics(network, control);
  EquilibriumEquations eq(dynamics);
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
  NewtonOutcome outcome = solveNewton(eq, x);
  result.iterations = outcome.iterations;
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
      const NewtonOutcome stage = solveNewton(eq, trial);
      result.iterations += stage.iterations;
      if (principal(stage, trial)) {
        x = trial;
        fraction = target;
        step = std::min(2.0 * step, 0.25);
      } else {
        step *= 0.5;
      }
    }
    dynamics.setInputs(inputs);
    outcome = solveNewton(eq, x);
    result.iterations += outcome.iterations;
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

}  // namespace cedplan
