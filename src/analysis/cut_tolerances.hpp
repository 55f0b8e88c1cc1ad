#pragma once
// Tolerances of the Theorem 3.1 cut check (SPEC §4), each with its reason.

namespace cedplan::detail {

// Theorem 3.1 verdict: a cut counts as violating only if its excess |Delta P_C| - C exceeds this
// times max(1, A+) (A+ = sum of the positive injections). The flow sums carry rounding of order
// 1e-16 * A+ per augmenting path; a cut exactly at capacity must not flip the verdict on rounding,
// and 1e-9 p.u. is far below any physically meaningful excess.
inline constexpr double kCutExcessTolerance = 1e-9;

// The injections count as identically zero (loadability +inf, no critical cut) when A+ is at most
// this times max(1, sum |P_Ref| + sum |P0_L|): exactly balanced inputs leave a_k = P_Ref - P0_L -
// D_k dw_COM with rounding residue of a few ulps of that sum.
inline constexpr double kZeroInjectionTolerance = 1e-12;

// Safety cap on the Dinkelbach/Newton steps of the loadability margin. Each step strictly lowers
// lambda to the ratio of a different cut, so the iteration is finite; the cap only guards against
// a floating-point pathology and is never reached in practice (a handful of steps is typical).
inline constexpr int kMaxLoadabilitySteps = 1000;

}  // namespace cedplan::detail
