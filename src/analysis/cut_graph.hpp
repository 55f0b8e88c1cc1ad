#pragma once
// The network as seen by the Theorem 3.1 cut check: one node per bus, except that all infinite
// buses share one grid node, with the injections a on the nodes and capacities C on the lines.
#include <cstddef>
#include <vector>

#include "cedplan/model/network.hpp"

namespace cedplan::detail {

struct CutGraph {
  struct Edge {
    std::size_t a;
    std::size_t b;
    double capacity;  // C of the line, p.u.
  };
  std::vector<std::size_t> node_of_bus;
  std::vector<double> injection;  // per node: sum of a_k of its buses
  std::vector<Edge> edges;        // per line, in line order
  double positive_total = 0.0;    // A+ = sum of the positive node injections

  [[nodiscard]] std::size_t numNodes() const { return injection.size(); }
};

[[nodiscard]] CutGraph makeCutGraph(const Network& network, const std::vector<double>& a);

// A node set with its imbalance a(S) and crossing capacity C(delta S), summed from the data.
struct NodeCut {
  std::vector<bool> side;  // per node
  double imbalance = 0.0;
  double capacity = 0.0;
};

[[nodiscard]] NodeCut evaluateCut(const CutGraph& graph, std::vector<bool> side);

// Routes lambda * a through the lines by one max-flow (super-source to the nodes with a > 0,
// nodes with a < 0 to the super-sink, each line both ways with capacity C).
struct Routing {
  double unrouted = 0.0;  // lambda*A+ - max flow = max over S of (lambda a(S) - C(delta S)), >= 0 up to rounding
  NodeCut min_cut;        // source side of the minimum cut: a maximizer of lambda a(S) - C(delta S)
};

[[nodiscard]] Routing routeScaled(const CutGraph& graph, double lambda);

}  // namespace cedplan::detail
