#pragma once
// The one adapter between the simulator and CVODE 6.4: owns the SUNDIALS objects, installs the
// right-hand side and analytic Jacobian of DroopDynamics (dense LU, or CSR + KLU above
// kSparseJacobianStates), and turns every failing return code into a CvodeFailure naming the
// call, the time and the flag.
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/simulation_result.hpp"
#include "run_monitor.hpp"

namespace cedplan::detail {

class CvodeFailure : public std::runtime_error {
 public:
  CvodeFailure(const std::string& message, bool non_finite)
      : std::runtime_error(message), non_finite_(non_finite) {}
  [[nodiscard]] bool nonFinite() const { return non_finite_; }

 private:
  bool non_finite_;
};

class CvodeIntegrator {
 public:
  // Throws CvodeFailure if SUNDIALS cannot be set up.
  CvodeIntegrator(const DroopDynamics& dynamics, double rtol, double atol, long max_steps);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // (Re)start at t0 from y0 (CVodeInit the first time, CVodeReInit after) and stop at t_stop.
  void start(double t0, std::span<const double> y0, double t_stop);
  // Moves the stop time on to t_stop (> the time reached) without a restart: the integration
  // continues from where it is, with its step size and order.
  void extendStop(double t_stop);
  // One internal step (CV_ONE_STEP), never past t_stop; returns the time reached.
  double step();
  // The interpolating polynomial of the last step in Taylor form about its end (StepPolynomial):
  // c_k = y^(k)(t_n) / k! from CVodeGetDky at t_n, k = 0..q (q CVodeGetLastOrder).
  void lastStepPolynomial(StepPolynomial& out) const;

  [[nodiscard]] std::span<const double> state() const;
  [[nodiscard]] IntegratorStats stats() const;

  struct Callbacks;  // C callbacks and their shared data (defined in the .cpp)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cedplan::detail
