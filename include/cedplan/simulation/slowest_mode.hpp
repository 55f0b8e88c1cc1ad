#pragma once
// The slowest mode of the linearized plain-droop dynamics (Theorem 3.2): the smallest nonzero
// eigenvalue of D^-1/2 L_W D^-1/2, by shift-invert Lanczos on its sparse matrix (O(nnz) memory,
// one sparse LU per call), so that it scales with the network like the rest of simulate.
#include <optional>
#include <span>

#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"
#include "cedplan/simulation/droop_dynamics.hpp"

namespace cedplan {

// The slowest nonzero decay rate (1/s) of -D^-1 L_W with L_W the Jacobian of `dynamics` at
// `state` (its symmetric part, when lossy lines make it non-symmetric): the smallest eigenvalue
// above 1e-9 of the spectral radius. Empty when there are no states or no such eigenvalue.
// Should Lanczos stop before its residual test is met, the estimate returned is never below the
// true rate (the extreme Ritz value of the inverse never exceeds its eigenvalue).
[[nodiscard]] std::optional<double> slowestRate(const DroopDynamics& dynamics, std::span<const double> state);

// Slowest nonzero decay rate of the linearized plain-droop dynamics at the steady state of
// `inputs` (Theorem 3.2), 1/s; empty when there is no steady state.
[[nodiscard]] std::optional<double> slowestDecayRate(const Network& network, const Injections& inputs);

// Theorem 3.2's slowest rate at zero line angles, where every line is stiffest: no principal
// state decays faster, so 1 / this rate is a lower bound on the slowest time constant (plain
// droop; CED gains >= 1 only add stiffness at their buses). Needs no steady state.
[[nodiscard]] std::optional<double> fastestSlowestDecayRate(const Network& network);

}  // namespace cedplan
