#pragma once
// Steady state of the droop / CED dynamics for constant inputs: every bus at one common
// frequency offset (0 with an infinite bus), found by a damped Newton method.
#include "cedplan/model/enum_names.hpp"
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
  std::string message;

  [[nodiscard]] bool converged() const { return status == EquilibriumStatus::Converged; }
};

// Preconditions: checkNetwork(network) and controlProblems(network, control) are empty, and
// `inputs` holds one finite value per bus. Started from the DC (linearized) solution — the
// first full Newton step from the flat start — with a backtracking line search; if that fails,
// a continuation in the injections from 0 to 1. Never throws for valid input.
[[nodiscard]] Equilibrium findEquilibrium(const Network& network, const ControlConfiguration& control,
                                          const Injections& inputs);

}  // namespace cedplan
