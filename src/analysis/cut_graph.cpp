#include "analysis/cut_graph.hpp"

#include <utility>

#include "analysis/max_flow.hpp"

namespace cedplan::detail {

CutGraph makeCutGraph(const Network& network, const std::vector<double>& a) {
  const std::size_t n = network.numBuses();
  CutGraph graph;
  graph.node_of_bus.resize(n);
  std::size_t grid_node = n;  // none yet
  std::size_t num_nodes = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (network.bus(BusIndex{k}).kind == BusKind::Infinite) {
      if (grid_node == n) grid_node = num_nodes++;
      graph.node_of_bus[k] = grid_node;
    } else {
      graph.node_of_bus[k] = num_nodes++;
    }
  }
  graph.injection.assign(num_nodes, 0.0);
  for (std::size_t k = 0; k < n; ++k) graph.injection[graph.node_of_bus[k]] += a[k];
  for (const double x : graph.injection)
    if (x > 0.0) graph.positive_total += x;
  graph.edges.reserve(network.numLines());
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& line = network.line(LineIndex{l});
    graph.edges.push_back({graph.node_of_bus[line.from.value()], graph.node_of_bus[line.to.value()],
                           network.capacity(LineIndex{l})});
  }
  return graph;
}

NodeCut evaluateCut(const CutGraph& graph, std::vector<bool> side) {
  NodeCut cut;
  cut.side = std::move(side);
  for (std::size_t v = 0; v < graph.numNodes(); ++v)
    if (cut.side[v]) cut.imbalance += graph.injection[v];
  for (const CutGraph::Edge& e : graph.edges)
    if (cut.side[e.a] != cut.side[e.b]) cut.capacity += e.capacity;
  return cut;
}

Routing routeScaled(const CutGraph& graph, double lambda) {
  const std::size_t n = graph.numNodes();
  const std::size_t source = n;
  const std::size_t sink = n + 1;
  FlowNetwork flow(n + 2);
  for (std::size_t v = 0; v < n; ++v) {
    const double demand = lambda * graph.injection[v];
    if (demand > 0.0) flow.addArc(source, v, demand);
    if (demand < 0.0) flow.addArc(v, sink, -demand);
  }
  for (const CutGraph::Edge& e : graph.edges) flow.addEdge(e.a, e.b, e.capacity);

  MaxFlowResult solved = flow.solve(source, sink);
  solved.source_side.resize(n);  // drop the terminals
  return {lambda * graph.positive_total - solved.value, evaluateCut(graph, std::move(solved.source_side))};
}

}  // namespace cedplan::detail
