#pragma once
// The gain laws of a CED inverter: the bounded gain of eq. (138) (SPEC §2; used by the simulator
// and by the worst-case duty bounds, analysis/duty_bounds.hpp), the barrier gain of Chapter 4's
// all-incident-line law (eq. (51), as restated in docs/file-format.md), and the loss-aware
// own-end limit a CED inverter enforces on a lossy line.
#include "cedplan/model/control_configuration.hpp"

namespace cedplan {

// Bounded gain gamma(|P|) of eq. (138) for a line with limit pmax.
[[nodiscard]] double boundedGain(double abs_flow, double pmax, double gamma_max, double epsilon);

// d gamma / d|P| of eq. (138); on the ramp's end points the slope of the interval to the right.
[[nodiscard]] double boundedGainSlope(double abs_flow, double pmax, double gamma_max, double epsilon);

// Barrier gain of the all-incident-line law, Chapter 4, eq. (51) in our restatement (the SPEC
// does not reprint (51)): gamma = 1 for |P| <= (1 - epsilon) pmax,
// gamma = 1 + C (|P| - (1 - epsilon) pmax) / (pmax - |P|) on ((1 - epsilon) pmax, pmax), so that
// gamma -> inf as |P| -> pmax; +inf at and beyond pmax (outside the law's domain: the simulator
// treats such a state as numerical trouble, never as a number).
[[nodiscard]] double barrierGain(double abs_flow, double pmax, double epsilon, double c);

// d gamma / d|P| of the barrier gain: C epsilon pmax / (pmax - |P|)^2 on the barrier's ramp, 0
// below it (the right-hand slope at the ramp's start), +inf at and beyond pmax.
[[nodiscard]] double barrierGainSlope(double abs_flow, double pmax, double epsilon, double c);

// gamma(|P|) of entry `ced`'s law for a line whose enforced limit is `limit`.
[[nodiscard]] double cedGain(const CedControl& ced, double abs_flow, double limit);
// d gamma / d|P| of the same.
[[nodiscard]] double cedGainSlope(const CedControl& ced, double abs_flow, double limit);

// The limit on |P| measured at `ced_end` that a CED inverter there enforces on `line` so that
// |P| <= pmax holds at both ends (eq. (1): a CED inverter measures its own end). Lossless: pmax.
// Lossy (G > 0, SPEC §2 flow), with k = ced_end, m the far end, a = V_k V_m, |Y| = sqrt(G^2+B^2):
// power flowing out of k loses on the way, so the far end is the smaller and pmax binds at k;
// power flowing into k from m arrives reduced, and the far end reaches pmax first, at the angle
// phi* = atan2(G, B) + asin((pmax - G V_m^2) / (a |Y|)), where k's own end carries
//   p* = pmax - G (V_k^2 + V_m^2 - 2 a cos phi*)   (pmax less the line's loss there).
// The limit is p* (< pmax) in both directions (one symmetric target, which the gain laws of
// eqs. (138) and (51) take in place of pmax; conservative for power flowing out).
// docs/file-format.md, "Lossy key lines", derives it.
[[nodiscard]] double cedFlowLimit(const Network& network, LineIndex line, BusIndex ced_end);

}  // namespace cedplan
