#pragma once
// Synchronization conditions over the whole input range (P_Ref in [pg_min, pg_max], P0_L in
// [0, pl_max] at every bus), through the DC angles x = B^T L^+ a of the frequency-agreement
// injections a (SPEC §4), linear in the inputs (docs/audit.md §3):
//  - DCB (Dörfler, Chertkov, Bullo, PNAS 110(6), 2013): ||x||_inf < 1. Exact on trees, an
//    approximation on meshed networks (neither necessary nor sufficient there);
//  - the cutset-projection ∞-norm test (after Jafarpour & Bullo, IEEE TAC 64(7), 2019):
//    ||x||_inf <= G(||P||_inf) with P = B^T L^+ B diag(C) the cutset projection; provably
//    sufficient on any graph (Brouwer on the cutset space; G is derived in docs/audit.md §3).
#include <optional>

#include "cedplan/analysis/dc_worst_case.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

struct SyncConditions {
  bool available = false;       // the network has a DC model (connected, D usable)
  double dcb_value = 0.0;       // max over the input box of ||x||_inf = max_l |f_DC,l(a)| / C_l
  LineIndex dcb_line;           // the line attaining it
  Injections dcb_corner;        // the input corner attaining it
  double projection_norm = 1.0; // ||P||_inf (1 on trees)
  double cutset_threshold = 0.0;  // G(||P||_inf)
  double cutset_alpha = 1.0;    // the splitting constant and ...
  double cutset_gamma = 0.0;    // ... the angle radius (rad) G was attained with
  [[nodiscard]] bool dcbPass() const { return dcb_value < 1.0; }
  [[nodiscard]] bool cutsetPass() const { return dcb_value <= cutset_threshold; }
  // Scale factors of all inputs' deviations a: DCB's (approximate) and the cutset test's (every
  // point of a range scaled by up to this much provably synchronizes).
  [[nodiscard]] double dcbMargin() const;
  [[nodiscard]] double cutsetMargin() const;
};

// Coefficients of the agreement injections: a_k = s_k - D_k * (sum_j s_j) / sum D without an
// infinite bus; a_k = s_k (the grid absorbs) with one. c_l(s) = sum_j w_j s_j for line l's DC
// angle x_l: the weights w per input bus (0 at infinite buses).
[[nodiscard]] std::vector<double> dcAngleWeights(const Network& network, const Ptdf& ptdf, LineIndex line);

// G(p) = max over 0 < alpha <= 1, 0 <= gamma < pi/2 of alpha*gamma - p*max_{|t|<=gamma}|alpha t - sin t|
// (p >= 1), evaluated on a grid refined twice: the returned value is attained at the returned
// (alpha, gamma), so the test it gives is sufficient whatever the grid.
struct CutsetThreshold {
  double value = 0.0;
  double alpha = 1.0;
  double gamma = 0.0;
};
[[nodiscard]] CutsetThreshold cutsetThreshold(double projection_norm);

// ||P||_inf of the cutset projection P_lm = (PTDF(l, from_m) - PTDF(l, to_m)) * C_m / C_l.
[[nodiscard]] double cutsetProjectionNorm(const Network& network, const Ptdf& ptdf);

// Both tests over the whole input box, with the corner that attains the largest DC angle.
[[nodiscard]] SyncConditions syncConditionsOverRange(const Network& network, const Ptdf& ptdf);

}  // namespace cedplan
