#include "cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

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
