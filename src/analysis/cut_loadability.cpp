#include "analysis/cut_loadability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "analysis/cut_tolerances.hpp"

namespace cedplan::detail {

namespace {

// The best cut that isolates one node: C(delta {v}) / |a_v|, on the side of positive imbalance.
// An upper bound on lambda* that is cheap (one pass over the lines) and often already tight.
NodeCut bestSingleNodeCut(const CutGraph& graph) {
  const std::size_t n = graph.numNodes();
  std::vector<double> incident_capacity(n, 0.0);
  for (const CutGraph::Edge& e : graph.edges) {
    if (e.a == e.b) continue;
    incident_capacity[e.a] += e.capacity;
    incident_capacity[e.b] += e.capacity;
  }
  std::size_t best = n;
  double best_ratio = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < n; ++v) {
    const double magnitude = std::abs(graph.injection[v]);
    if (magnitude == 0.0) continue;
    const double ratio = incident_capacity[v] / magnitude;
    if (best == n || ratio < best_ratio) {
      best = v;
      best_ratio = ratio;
    }
  }
  const bool positive = graph.injection[best] > 0.0;
  std::vector<bool> side(n, !positive);
  side[best] = positive;
  return evaluateCut(graph, std::move(side));
}

// A cut must leave buses on both sides: S = V has C = 0 and a(V) = 0 up to rounding, and a
// rounding-positive a(V) would pass for a ratio of 0.
bool isProper(const NodeCut& cut) {
  const auto inside = std::count(cut.side.begin(), cut.side.end(), true);
  return inside > 0 && static_cast<std::size_t>(inside) < cut.side.size();
}

}  // namespace

Loadability loadabilityMargin(const CutGraph& graph, const std::optional<NodeCut>& seed) {
  Loadability result;
  result.critical = bestSingleNodeCut(graph);
  result.lambda = result.critical.capacity / result.critical.imbalance;
  if (seed && isProper(*seed) && seed->imbalance > 0.0 && seed->capacity / seed->imbalance < result.lambda) {
    result.critical = *seed;
    result.lambda = seed->capacity / seed->imbalance;
  }

  // Newton on g(lambda) = max_S (lambda a(S) - C(delta S)), convex piecewise linear with g = 0 on
  // [0, lambda*]: the maximizing cut S of g(lambda) (the min cut of routing lambda*a) has a root
  // C(delta S) / a(S) < lambda whenever lambda > lambda*; at lambda* no cut does better.
  for (int step = 0; step < kMaxLoadabilitySteps; ++step) {
    Routing routing = routeScaled(graph, result.lambda);
    const NodeCut& cut = routing.min_cut;
    if (!isProper(cut) || !(cut.imbalance > 0.0)) break;
    const double ratio = cut.capacity / cut.imbalance;
    if (!(ratio < result.lambda)) break;
    result.lambda = ratio;
    result.critical = std::move(routing.min_cut);
  }
  return result;
}

}  // namespace cedplan::detail
