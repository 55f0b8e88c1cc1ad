#include "analysis/cycle_lines.hpp"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/biconnected_components.hpp>
#include <boost/property_map/property_map.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace cedplan::detail {

namespace {
struct EdgeData {
  std::size_t line = 0;       // the line this edge is
  std::size_t component = 0;  // written by biconnected_components
};
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property, EdgeData>;
}  // namespace

std::vector<bool> linesOnCycles(const Network& network) {
  Graph graph(network.numBuses());
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& line = network.line(LineIndex{l});
    boost::add_edge(line.from.value(), line.to.value(), EdgeData{l, 0}, graph);
  }
  const auto component = boost::get(&EdgeData::component, graph);
  const std::size_t count = boost::biconnected_components(graph, component);
  // A bridge is a biconnected component of exactly one edge; every other component is cyclic.
  std::vector<std::size_t> edges_in(count, 0);
  for (const auto e : boost::make_iterator_range(boost::edges(graph))) ++edges_in[graph[e].component];
  std::vector<bool> on_cycle(network.numLines(), false);
  for (const auto e : boost::make_iterator_range(boost::edges(graph)))
    on_cycle[graph[e].line] = edges_in[graph[e].component] > 1;
  return on_cycle;
}

}  // namespace cedplan::detail
