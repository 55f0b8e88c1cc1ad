#pragma once
// A small capacitated graph solved by Boost.Graph's Boykov-Kolmogorov max-flow; Boost stays
// inside max_flow.cpp. Private to the analysis module (used by the Theorem 3.1 cut check).
#include <cstddef>
#include <vector>

namespace cedplan::detail {

struct MaxFlowResult {
  double value = 0.0;              // flow value source -> sink
  std::vector<bool> source_side;   // per node: reachable from the source in the final residual graph
};

class FlowNetwork {
 public:
  explicit FlowNetwork(std::size_t num_nodes) : num_nodes_(num_nodes) {}

  [[nodiscard]] std::size_t numNodes() const { return num_nodes_; }
  // A one-way arc from -> to; capacity >= 0 and finite.
  void addArc(std::size_t from, std::size_t to, double capacity);
  // An undirected edge: up to `capacity` in either direction.
  void addEdge(std::size_t a, std::size_t b, double capacity);

  // Maximum flow from source to sink (source != sink). source_side is the set of nodes reachable
  // from the source along residual capacities > 0, the criterion Boykov-Kolmogorov stops on, so it
  // is the source side of a minimum cut of the flow found (sink excluded).
  [[nodiscard]] MaxFlowResult solve(std::size_t source, std::size_t sink) const;

 private:
  struct Arc {
    std::size_t from;
    std::size_t to;
    double capacity;          // forward
    double reverse_capacity;  // backward (equal to capacity for an undirected edge, else 0)
  };
  std::size_t num_nodes_;
  std::vector<Arc> arcs_;
};

}  // namespace cedplan::detail
