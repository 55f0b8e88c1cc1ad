#include "cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/OrderingMethods>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cedplan/simulation/tolerances.hpp"

namespace cedplan::detail {

namespace {

bool allFinite(std::span<const double> v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

std::string flagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name != nullptr ? name : "unknown flag";
  std::free(name);
  return out;
}

// Plain droop on lossless lines: diag(D) (I - gamma J) = diag(D) + gamma L_W(theta) is symmetric,
// and positive definite while every weight C cos(theta) is positive (the principal region,
// Def. 3.8) or gamma is small enough. The Newton systems are then solved by a sparse Cholesky
// factorization (AMD ordering, analysed once; half the work of an LU); a setup whose matrix is not
// positive definite falls back to KLU's LU for that setup.
class CholeskySolver {
 public:
  // Takes ownership of `lu`, the fallback.
  CholeskySolver(const DroopDynamics& dynamics, SUNLinearSolver lu) : lu_(lu) {
    for (std::size_t s = 0; s < dynamics.numStates(); ++s) damping_.push_back(dynamics.dampingOf(s));
  }
  ~CholeskySolver() { SUNLinSolFree(lu_); }
  CholeskySolver(const CholeskySolver&) = delete;
  CholeskySolver& operator=(const CholeskySolver&) = delete;

  // A SUNLinearSolver whose content is a new CholeskySolver (freed with it); null if out of memory.
  static SUNLinearSolver create(const DroopDynamics& dynamics, SUNLinearSolver lu, SUNContext context) {
    SUNLinearSolver s = SUNLinSolNewEmpty(context);
    if (s == nullptr) {
      SUNLinSolFree(lu);
      return nullptr;
    }
    s->content = new CholeskySolver(dynamics, lu);
    s->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
    s->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
    s->ops->initialize = [](SUNLinearSolver ls) { return self(ls).initialize(); };
    s->ops->setup = [](SUNLinearSolver ls, SUNMatrix a) { return self(ls).setup(a); };
    s->ops->solve = [](SUNLinearSolver ls, SUNMatrix a, N_Vector x, N_Vector b, realtype tol) {
      return self(ls).solve(a, x, b, tol);
    };
    s->ops->lastflag = [](SUNLinearSolver ls) { return static_cast<sunindextype>(self(ls).last_flag_); };
    s->ops->free = [](SUNLinearSolver ls) {
      if (ls == nullptr) return SUNLS_SUCCESS;
      delete &self(ls);
      ls->content = nullptr;
      SUNLinSolFreeEmpty(ls);
      return SUNLS_SUCCESS;
    };
    return s;
  }

 private:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  static CholeskySolver& self(SUNLinearSolver ls) { return *static_cast<CholeskySolver*>(ls->content); }

  int initialize() { return last_flag_ = SUNLinSolInitialize(lu_); }

  // The CSR rows of A scaled by D, read as a column-major matrix: its transpose, the same
  // symmetric matrix; the Cholesky factorization reads its lower triangle.
  int setup(SUNMatrix a) {
    const auto n = static_cast<std::size_t>(SUNSparseMatrix_Rows(a));
    const sunindextype* rows = SUNSparseMatrix_IndexPointers(a);
    const sunindextype* columns = SUNSparseMatrix_IndexValues(a);
    const realtype* values = SUNSparseMatrix_Data(a);
    const auto nnz = static_cast<std::size_t>(rows[n]);
    const bool same_pattern = outer_.size() == n + 1 && inner_.size() == nnz &&
                              std::equal(inner_.begin(), inner_.end(), columns) &&
                              std::equal(outer_.begin(), outer_.end(), rows);
    if (!same_pattern) {
      outer_.assign(rows, rows + n + 1);
      inner_.assign(columns, columns + nnz);
      scaled_.assign(nnz, 0.0);
      analysed_ = false;
    }
    for (std::size_t r = 0; r < n; ++r)
      for (auto k = static_cast<std::size_t>(rows[r]); k < static_cast<std::size_t>(rows[r + 1]); ++k)
        scaled_[k] = damping_[r] * values[k];
    const Eigen::Map<const Matrix> m(static_cast<int>(n), static_cast<int>(n), static_cast<int>(nnz), outer_.data(),
                                     inner_.data(), scaled_.data());
    if (!analysed_) {
      cholesky_.analyzePattern(m);
      analysed_ = true;
    }
    cholesky_.factorize(m);
    use_lu_ = cholesky_.info() != Eigen::Success;
    return last_flag_ = use_lu_ ? SUNLinSolSetup(lu_, a) : SUNLS_SUCCESS;
  }

  // A x = b as (D A) x = D b.
  int solve(SUNMatrix a, N_Vector x, N_Vector b, realtype tol) {
    if (use_lu_) return last_flag_ = SUNLinSolSolve(lu_, a, x, b, tol);
    const auto n = static_cast<Eigen::Index>(damping_.size());
    const Eigen::Map<const Eigen::VectorXd> d(damping_.data(), n);
    const Eigen::Map<const Eigen::VectorXd> rhs(N_VGetArrayPointer(b), n);
    Eigen::Map<Eigen::VectorXd> out(N_VGetArrayPointer(x), n);
    out = cholesky_.solve(d.cwiseProduct(rhs));
    return last_flag_ = cholesky_.info() == Eigen::Success ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_UNREC;
  }

  SUNLinearSolver lu_;
  std::vector<double> damping_;
  std::vector<int> outer_, inner_;
  std::vector<double> scaled_;
  Eigen::SimplicialLLT<Matrix, Eigen::Lower, Eigen::AMDOrdering<int>> cholesky_;
  bool analysed_ = false;
  bool use_lu_ = false;
  int last_flag_ = SUNLS_SUCCESS;
};

}  // namespace

struct CvodeIntegrator::Impl {
  const DroopDynamics& dynamics;
  std::size_t n;
  bool sparse;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector view = nullptr;  // no data of its own: points at a caller's array (lastStepPolynomial)
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* cvode = nullptr;
  bool initialized = false;
  int restarts = 0;
  IntegratorStats finished;  // counters of the segments before the last CVodeReInit
  double rtol;
  double atol;
  long max_steps;
  double t_stop = 0.0;
  double t_now = 0.0;
  // Shared with the callbacks.
  std::vector<double> jac_values;
  bool last_rhs_non_finite = false;
  std::string last_cvode_message;

  Impl(const DroopDynamics& d, double r, double a, long m)
      : dynamics(d), n(d.numStates()), sparse(n > simulation_tolerance::kSparseJacobianStates),
        rtol(r), atol(a), max_steps(m), jac_values(d.jacobianPattern().column.size(), 0.0) {}

  ~Impl() {
    if (cvode != nullptr) CVodeFree(&cvode);
    if (solver != nullptr) SUNLinSolFree(solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (view != nullptr) N_VDestroy(view);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  // The single place where CVODE return codes become errors.
  void check(int flag, const char* call) const {
    if (flag >= 0) return;
    std::ostringstream msg;
    msg << call << " failed at t = " << t_now << ": " << flagName(flag);
    if (!last_cvode_message.empty()) msg << " (" << last_cvode_message << ")";
    throw CvodeFailure(msg.str(), last_rhs_non_finite);
  }
  void require(const void* object, const char* call) const {
    if (object == nullptr) throw CvodeFailure(std::string(call) + " failed: out of memory", false);
  }
};

struct CvodeIntegrator::Callbacks {
  static int rhs(realtype, N_Vector y, N_Vector ydot, void* data) {
    auto& impl = *static_cast<Impl*>(data);
    const std::span<const double> state(N_VGetArrayPointer(y), impl.n);
    const std::span<double> rate(N_VGetArrayPointer(ydot), impl.n);
    impl.last_rhs_non_finite = !allFinite(state);
    if (impl.last_rhs_non_finite) return 1;  // recoverable: CVODE retries with a smaller step
    impl.dynamics.derivative(state, rate);
    impl.last_rhs_non_finite = !allFinite(rate);
    return impl.last_rhs_non_finite ? 1 : 0;
  }

  static int jacobian(realtype, N_Vector y, N_Vector, SUNMatrix jac, void* data, N_Vector, N_Vector,
                      N_Vector) {
    auto& impl = *static_cast<Impl*>(data);
    const std::span<const double> state(N_VGetArrayPointer(y), impl.n);
    impl.dynamics.jacobianValues(state, impl.jac_values);
    if (!allFinite(impl.jac_values)) return 1;
    const JacobianPattern& p = impl.dynamics.jacobianPattern();
    if (impl.sparse) {
      sunindextype* row_ptr = SUNSparseMatrix_IndexPointers(jac);
      sunindextype* cols = SUNSparseMatrix_IndexValues(jac);
      realtype* values = SUNSparseMatrix_Data(jac);
      for (std::size_t r = 0; r <= impl.n; ++r) row_ptr[r] = static_cast<sunindextype>(p.row_start[r]);
      for (std::size_t k = 0; k < p.column.size(); ++k) {
        cols[k] = static_cast<sunindextype>(p.column[k]);
        values[k] = impl.jac_values[k];
      }
    } else {
      SUNMatZero(jac);
      for (std::size_t r = 0; r < impl.n; ++r)
        for (std::size_t k = p.row_start[r]; k < p.row_start[r + 1]; ++k)
          SM_ELEMENT_D(jac, static_cast<sunindextype>(r), static_cast<sunindextype>(p.column[k])) =
              impl.jac_values[k];
    }
    return 0;
  }

  // Keeps CVODE's own text of the last error for the failure message; warnings are dropped.
  static void error(int code, const char*, const char* function, char* message, void* data) {
    if (code >= 0) return;
    auto& impl = *static_cast<Impl*>(data);
    impl.last_cvode_message = std::string(function) + ": " + message;
  }
};

CvodeIntegrator::CvodeIntegrator(const DroopDynamics& dynamics, double rtol, double atol, long max_steps)
    : impl_(std::make_unique<Impl>(dynamics, rtol, atol, max_steps)) {
  Impl& m = *impl_;
  m.check(SUNContext_Create(nullptr, &m.context), "SUNContext_Create");
  const auto n = static_cast<sunindextype>(m.n);
  m.y = N_VNew_Serial(n, m.context);
  m.require(m.y, "N_VNew_Serial");
  m.view = N_VNewEmpty_Serial(n, m.context);
  m.require(m.view, "N_VNewEmpty_Serial");
  if (m.sparse) {
    m.matrix = SUNSparseMatrix(n, n, static_cast<sunindextype>(m.jac_values.size()), CSR_MAT, m.context);
    m.require(m.matrix, "SUNSparseMatrix");
    m.solver = SUNLinSol_KLU(m.y, m.matrix, m.context);
    m.require(m.solver, "SUNLinSol_KLU");
    if (dynamics.symmetricWhenScaled()) {
      m.solver = CholeskySolver::create(dynamics, m.solver, m.context);
      m.require(m.solver, "SUNLinSolNewEmpty");
    }
  } else {
    m.matrix = SUNDenseMatrix(n, n, m.context);
    m.require(m.matrix, "SUNDenseMatrix");
    m.solver = SUNLinSol_Dense(m.y, m.matrix, m.context);
    m.require(m.solver, "SUNLinSol_Dense");
  }
  m.cvode = CVodeCreate(CV_BDF, m.context);
  m.require(m.cvode, "CVodeCreate");
  m.check(CVodeSetErrHandlerFn(m.cvode, &Callbacks::error, &m), "CVodeSetErrHandlerFn");
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::start(double t0, std::span<const double> y0, double t_stop) {
  Impl& m = *impl_;
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(m.y));
  m.t_now = t0;
  m.t_stop = t_stop;
  m.last_cvode_message.clear();
  if (!m.initialized) {
    m.check(CVodeInit(m.cvode, &Callbacks::rhs, t0, m.y), "CVodeInit");
    m.check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
    m.check(CVodeSStolerances(m.cvode, m.rtol, m.atol), "CVodeSStolerances");
    m.check(CVodeSetLinearSolver(m.cvode, m.solver, m.matrix), "CVodeSetLinearSolver");
    m.check(CVodeSetJacFn(m.cvode, &Callbacks::jacobian), "CVodeSetJacFn");
    m.check(CVodeSetMaxNumSteps(m.cvode, m.max_steps), "CVodeSetMaxNumSteps");
    m.initialized = true;
  } else {
    m.finished = stats();  // CVodeReInit resets CVODE's counters
    m.check(CVodeReInit(m.cvode, t0, m.y), "CVodeReInit");
    ++m.restarts;
  }
  m.check(CVodeSetStopTime(m.cvode, t_stop), "CVodeSetStopTime");
}

void CvodeIntegrator::extendStop(double t_stop) {
  Impl& m = *impl_;
  m.t_stop = t_stop;
  m.check(CVodeSetStopTime(m.cvode, t_stop), "CVodeSetStopTime");
}

double CvodeIntegrator::step() {
  Impl& m = *impl_;
  double t = m.t_now;
  const int flag = CVode(m.cvode, m.t_stop, m.y, &t, CV_ONE_STEP);
  m.check(flag, "CVode");
  m.t_now = t;
  if (!allFinite(state())) throw CvodeFailure("CVode returned a non-finite state at t = " + std::to_string(t), true);
  return t;
}

void CvodeIntegrator::lastStepPolynomial(StepPolynomial& out) const {
  const Impl& m = *impl_;
  int order = 0;
  m.check(CVodeGetLastOrder(m.cvode, &order), "CVodeGetLastOrder");
  double t_n = 0.0;  // CVODE's own step end (the time returned is t_stop when within round-off of it)
  m.check(CVodeGetCurrentTime(m.cvode, &t_n), "CVodeGetCurrentTime");
  out.t_end = t_n;
  out.order = static_cast<std::size_t>(order);
  out.size = m.n;
  out.coefficients.resize((out.order + 1) * m.n);
  double factorial = 1.0;
  for (int k = 0; k <= order; ++k) {
    if (k > 0) factorial *= k;
    double* const c = out.coefficients.data() + static_cast<std::size_t>(k) * m.n;
    N_VSetArrayPointer(c, m.view);
    m.check(CVodeGetDky(m.cvode, t_n, k, m.view), "CVodeGetDky");
    if (k > 1)
      for (std::size_t s = 0; s < m.n; ++s) c[s] /= factorial;
  }
}

std::span<const double> CvodeIntegrator::state() const {
  return {N_VGetArrayPointer(impl_->y), impl_->n};
}

IntegratorStats CvodeIntegrator::stats() const {
  const Impl& m = *impl_;
  IntegratorStats s = m.finished;
  s.restarts = m.restarts;
  s.sparse = m.sparse;
  if (!m.initialized) return s;
  long steps = 0, rhs = 0, jac = 0, iters = 0, test_fails = 0, conv_fails = 0;
  // Statistics getters cannot fail on an initialized solver; their flags carry no information.
  (void)CVodeGetNumSteps(m.cvode, &steps);
  (void)CVodeGetNumRhsEvals(m.cvode, &rhs);
  (void)CVodeGetNumJacEvals(m.cvode, &jac);
  (void)CVodeGetNumNonlinSolvIters(m.cvode, &iters);
  (void)CVodeGetNumErrTestFails(m.cvode, &test_fails);
  (void)CVodeGetNumNonlinSolvConvFails(m.cvode, &conv_fails);
  s.steps += steps;
  s.rhs_evals += rhs;
  s.jacobian_evals += jac;
  s.nonlinear_iterations += iters;
  s.error_test_failures += test_fails;
  s.nonlinear_failures += conv_fails;
  return s;
}

}  // namespace cedplan::detail
