#include "analysis/max_flow.hpp"

// GCC 12 reports a false -Wmaybe-uninitialized inside Boost 1.74's adjacency_list edge iterator
// (a boost::optional member) once inlined into the max-flow; the warning is in Boost's code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/property_map/property_map.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <deque>

namespace cedplan::detail {

namespace {

using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using EdgeDescriptor = Traits::edge_descriptor;

struct EdgeData {
  double capacity = 0.0;
  double residual = 0.0;
  EdgeDescriptor reverse;
};

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property, EdgeData>;

// Adds a -> b with capacity c_ab and its paired reverse b -> a with capacity c_ba. An undirected
// edge is the pair with c_ab = c_ba = C: pushing f one way frees f of the other way's residual.
void addPair(Graph& g, std::size_t a, std::size_t b, double c_ab, double c_ba) {
  const EdgeDescriptor forward = boost::add_edge(a, b, g).first;
  const EdgeDescriptor backward = boost::add_edge(b, a, g).first;
  g[forward].capacity = c_ab;
  g[backward].capacity = c_ba;
  g[forward].reverse = backward;
  g[backward].reverse = forward;
}

}  // namespace

void FlowNetwork::addArc(std::size_t from, std::size_t to, double capacity) {
  arcs_.push_back({from, to, capacity, 0.0});
}

void FlowNetwork::addEdge(std::size_t a, std::size_t b, double capacity) {
  arcs_.push_back({a, b, capacity, capacity});
}

MaxFlowResult FlowNetwork::solve(std::size_t source, std::size_t sink) const {
  Graph g(num_nodes_);
  for (const Arc& arc : arcs_) {
    if (arc.from == arc.to) continue;  // a self-loop carries nothing across any cut
    addPair(g, arc.from, arc.to, arc.capacity, arc.reverse_capacity);
  }

  std::vector<EdgeDescriptor> predecessor(num_nodes_);
  std::vector<boost::default_color_type> color(num_nodes_);
  std::vector<long> distance(num_nodes_);
  const auto index = boost::get(boost::vertex_index, g);
  MaxFlowResult result;
  result.value = boost::boykov_kolmogorov_max_flow(
      g, boost::get(&EdgeData::capacity, g), boost::get(&EdgeData::residual, g),
      boost::get(&EdgeData::reverse, g), boost::make_iterator_property_map(predecessor.begin(), index),
      boost::make_iterator_property_map(color.begin(), index),
      boost::make_iterator_property_map(distance.begin(), index), index, source, sink);

  // Reachability on residual > 0. Boykov-Kolmogorov does not update the reverse residuals of
  // terminal arcs in its first phase; a forward search from the source that never expands the
  // sink does not use them.
  result.source_side.assign(num_nodes_, false);
  std::deque<std::size_t> queue{source};
  result.source_side[source] = true;
  while (!queue.empty()) {
    const std::size_t u = queue.front();
    queue.pop_front();
    if (u == sink) continue;
    for (const auto& e : boost::make_iterator_range(boost::out_edges(u, g))) {
      const std::size_t v = boost::target(e, g);
      if (!result.source_side[v] && g[e].residual > 0.0) {
        result.source_side[v] = true;
        queue.push_back(v);
      }
    }
  }
  result.source_side[sink] = false;
  return result;
}

}  // namespace cedplan::detail
