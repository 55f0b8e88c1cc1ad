#pragma once
// Steady state of the droop / CED dynamics for constant inputs: every bus at one common
// frequency offset (0 with an infinite bus), found by a damped Newton method.
#include "cedplan/model/enum_names.hpp"
#include <span>
#include <string>
#include <vector>

#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"
#include "cedplan/model/bounded_gain.hpp"

namespace cedplan {

enum class EquilibriumStatus {
  Converged,               // found, inside the principal region
  NoConvergence,           // Newton and its continuation fallback failed: likely none exists
  OutsidePrincipalRegion,  // a solution with some |theta_line| >= pi/2 (not accepted)
};

template <>
struct EnumNames<EquilibriumStatus> {
  static constexpr std::array<EnumName<EquilibriumStatus>, 3> entries{{{EquilibriumStatus::Converged, "converged"}, {EquilibriumStatus::NoConvergence, "no_convergence"}, {EquilibriumStatus::OutsidePrincipalRegion, "outside_principal_region"}}};
};

struct Equilibrium {
  EquilibriumStatus status = EquilibriumStatus::NoConvergence;
  std::vector<double> angles;  // per bus, rad; infinite bus (or else the first bus) at 0
  double frequency = 0.0;      // common Delta omega, rad/s
  int iterations = 0;          // Newton iterations, all continuation stages included
  double residual = 0.0;       // max bus power mismatch, p.u.
  int cholesky_solves = 0;     // Newton systems solved by the sparse Cholesky factorization
  int lu_solves = 0;           // ... by the sparse LU (lossy / CED networks, or the fallback)
  std::string message;

  [[nodiscard]] bool converged() const { return status == EquilibriumStatus::Converged; }
};

// How the Newton systems are solved. Automatic: lossless plain droop (no CED entry) by a sparse
// Cholesky factorization of the symmetric reduced system, with the sparse LU of the full system
// when that is not positive definite; anything else by the sparse LU. SparseLU: always the LU
// (the reference the tests compare the Cholesky path with).
enum class NewtonFactorization { Automatic, SparseLU };

// Preconditions: checkNetwork(network) and controlProblems(network, control) are empty, and
// `inputs` holds one finite value per bus. Started from the DC (linearized) solution — the
// first full Newton step from the flat start — with a backtracking line search; if that fails,
// a continuation in the injections from 0 to 1. Never throws for valid input.
[[nodiscard]] Equilibrium findEquilibrium(const Network& network, const ControlConfiguration& control,
                                          const Injections& inputs,
                                          NewtonFactorization factorization = NewtonFactorization::Automatic);

// One full Newton step of findEquilibrium's power mismatch at `angles` (rad, per bus; the
// reference bus's value is kept) and `frequency` (rad/s; ignored with an infinite bus).
struct NewtonStep {
  bool solved = false;          // false: no factorization gave a finite step (singular system)
  bool cholesky = false;        // solved by the Cholesky factorization
  std::vector<double> angles;   // per bus, rad; 0 at the reference or infinite bus
  double frequency = 0.0;       // rad/s; 0 with an infinite bus
};
[[nodiscard]] NewtonStep equilibriumNewtonStep(const Network& network, const ControlConfiguration& control,
                                               const Injections& inputs, std::span<const double> angles,
                                               double frequency, NewtonFactorization factorization);

}  // namespace cedplan
