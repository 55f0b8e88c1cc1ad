#pragma once
// Named tolerances and thresholds of the verification simulator, each with its reason.
#include <cstddef>
#include <numbers>

namespace cedplan::simulation_tolerance {

// Newton accepts an equilibrium when every bus's power mismatch is below this (p.u.):
// six orders below the 1e-6 agreement the tests ask of simulated steady states.
inline constexpr double kEquilibriumMismatch = 1e-11;

// Newton iterations per solve; a quadratically converging solve from the DC start needs < 10.
inline constexpr int kNewtonMaxIterations = 60;

// Smallest step length of the backtracking line search before a Newton solve gives up.
inline constexpr double kNewtonMinStepLength = 1.0 / 4096.0;

// Smallest load fraction step of the continuation fallback before the solve reports failure.
inline constexpr double kContinuationMinStep = 1.0 / 1024.0;

// Principal region (Def. 3.8): every line angle strictly inside (-pi/2, pi/2).
inline constexpr double kPrincipalAngle = std::numbers::pi / 2.0;

// Final frequency spread (rad/s) below which the run counts as frequency-synchronized:
// 1.6e-5 Hz, far below metering accuracy, far above the integration error at default tolerances.
inline constexpr double kSynchronizedSpread = 1e-4;

// A run judged synchronized must have lasted this many time constants of the network's slowest
// mode (Theorem 3.2) after its last step (e^-5 ~ 0.7 % of the deviation left): else the small
// spread may only mean that the dynamics are slow (all R tiny: time constants of 1e9 s), and the
// judgement is Inconclusive. The spread band scales with the frequency the network settles at:
// kSynchronizedSpread x max(1 rad/s, |predicted COM frequency|) (all R huge: COM at 1e3 rad/s,
// where the integration error of a frequency alone is ~rtol x 1e3).
inline constexpr double kSettleTimeConstants = 5.0;

// A run still settling at its nominal end is extended from its final state (docs/verification.md,
// "Durations and the extension") up to this cap: max(kExtensionCapFactor x duration,
// duration + kExtensionCapAllowance) s in all. Four times the nominal length covers a run judged
// too early by a factor of four; the allowance gives short file scenarios ten minutes, the
// generated scenarios' longest nominal settling window.
inline constexpr double kExtensionCapFactor = 4.0;
inline constexpr double kExtensionCapAllowance = 600.0;  // s

// Each chunk of an extension aims at a spread this fraction of the band (predicted from the slowest
// rate at the final inputs' steady state): the rate is of the linearization, so the margin absorbs
// a slower nonlinear approach without a chunk that ends just above the band.
inline constexpr double kExtensionTargetFraction = 0.1;

// Band for the settling time (rad/s, ~1.6e-4 Hz): the settling time is the last time the
// frequency spread was above it.
inline constexpr double kSettleBand = 1e-3;

// Phase slip (loss of synchronization): a line angle that crosses +-pi, or stays outside the
// principal region for this long (s) — no stable first-order transient lingers there that long.
// A line that starts outside the principal region (a given initial state, e.g. near an unstable
// equilibrium) starts the dwell clock only once it has been inside: its first stay is the start.
// Both are measured from the branch the line starts on (its angle wrapped into (-pi, pi]), so a
// start near a winding-number-1 equilibrium is not a slip until an angle crosses +-pi from it.
inline constexpr double kSlipAngle = std::numbers::pi;
inline constexpr double kSlipDwellTime = 1.0;

// Frequencies given with an initial state (rad/s) must match those the first-order model (eq. 7)
// gives at the given angles to within kInitialFrequencyTolerance x max(1, |implied|): a value
// transcribed to 6 digits passes, a frequency the angles cannot have is refused.
inline constexpr double kInitialFrequencyTolerance = 1e-6;

// Slack (p.u.) when checking a CED inverter's P_G against its [pg_min, pg_max]: above the
// integration error of P_G at default tolerances, far below any rating decision.
inline constexpr double kRatingSlack = 1e-6;

// Above this many states the Jacobian is a CSR matrix factored by KLU; below, a dense LU is
// cheaper (a 60x60 dense LU is ~7e4 flops, comparable to KLU's bookkeeping on a sparse mesh).
inline constexpr std::size_t kSparseJacobianStates = 60;

// Golden-section iterations that locate a flow peak inside one internal step: 0.618^40 ~ 4e-9
// of the step, so the peak value is exact to the interpolant's accuracy.
inline constexpr int kPeakRefinementIterations = 40;

}  // namespace cedplan::simulation_tolerance
