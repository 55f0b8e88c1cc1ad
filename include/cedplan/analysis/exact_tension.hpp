#pragma once
// Exact tension bounds for --method lp (docs/lp-method.md, "Exact tension bounds").
//
// Lemma 6.1 bounds the tension of key line (k, m), eqs. (144)-(145), by a sum of separately
// bounded terms: the inputs of k and m, and each other line's flow at k and m. Here the flow
// terms are bounded jointly instead: one LP maximizes (and one minimizes) their weighted sum
// over the flow relaxation of the key line set (KCL at every bus with the actual injections,
// the range box, |P| <= pmax on key lines, optional capacity rows), while the input terms
// P_Ref - P0_L of k and m keep their box extremes. Never looser than eqs. (144)-(145) with
// bounds from the same relaxation (or a weaker one: faithful, tightened).
#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/analysis/tension.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// One CLP model for a key line set, reused (warm-started) for every key line and CED end
// of that set. The network must outlive it. Not thread-safe.
class ExactTension {
 public:
  ExactTension(const Network& network, const KeyLineSet& key, FlowRelaxationOptions options = {});

  // tau_max / tau_min of key line `line` seen from its CED end, rad/s. Finite whenever `line`
  // is in the key set (by KCL at k and m the flow terms are f(k->m) (1/D_k + 1/D_m) minus the
  // actual injections over D, all bounded); +-inf is possible only for a line outside it.
  // Throws LpSolveError when CLP fails or the range admits no balanced operating point.
  [[nodiscard]] TensionBounds bounds(LineIndex line, BusIndex ced_end);

 private:
  const Network& network_;
  FlowRelaxation relaxation_;
  std::vector<RelaxationTerm> terms_;
};

// One-shot form of ExactTension::bounds (builds the model; prefer ExactTension for many lines).
[[nodiscard]] TensionBounds exactTensionBounds(const Network& network, const KeyLineSet& key, LineIndex line,
                                               BusIndex ced_end, const FlowRelaxationOptions& options = {});

// Both are valid bounds on the same tension, so the tighter of each side is too.
[[nodiscard]] TensionBounds tighterTension(const TensionBounds& a, const TensionBounds& b);

}  // namespace cedplan
