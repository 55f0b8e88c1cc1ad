#pragma once
#include <optional>

#include "analysis/cut_graph.hpp"

namespace cedplan::detail {

struct Loadability {
  double lambda = 0.0;         // lambda* = min over cuts with a(S) > 0 of C(delta S) / a(S)
  NodeCut critical;            // a cut attaining it, a(S) > 0; lambda == capacity / imbalance
};

// Loadability margin by Dinkelbach / Newton iteration on parametric max-flow. Precondition: the
// graph's injections are not identically zero. `seed`, if given, is a cut with a(S) > 0 (e.g. the
// violating cut of the lambda = 1 check) used to start below the single-node bound.
[[nodiscard]] Loadability loadabilityMargin(const CutGraph& graph, const std::optional<NodeCut>& seed);

}  // namespace cedplan::detail
