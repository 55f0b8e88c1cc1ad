// Layout of the network diagram: Kamada-Kawai spring layout (Boost.Graph) per connected
// component, started from circle_graph_layout so that the result depends only on the input.
#include <algorithm>
#include <cmath>
#include <map>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/circle_layout.hpp>
#include <boost/graph/kamada_kawai_spring_layout.hpp>
#include <boost/graph/topology.hpp>

#include "cedplan/report/network_diagram.hpp"

namespace cedplan {

namespace {

// Above this many buses the O(n^2)-per-sweep spring layout is skipped: the circle stays.
constexpr std::size_t kMaxSpringBuses = 400;

using Topology = boost::square_topology<>;
using Point = Topology::point_type;
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, double>>;

// Boost's tolerance test, with a cap on the number of moves so that an oscillating layout ends.
struct BoundedTolerance {
  boost::layout_tolerance<double> tolerance{1e-4};
  std::size_t calls = 0;
  std::size_t max_calls = 0;
  template <typename G>
  bool operator()(double delta_p, typename boost::graph_traits<G>::vertex_descriptor p, const G& g, bool global) {
    return ++calls > max_calls || tolerance.operator()<G>(delta_p, p, g, global);
  }
};

// Positions of one connected component (local bus numbers 0..n-1, edges between them).
std::vector<DiagramPoint> layoutComponent(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& edges) {
  if (n == 1) return {{0.0, 0.0}};
  if (n == 2) return {{-0.5, 0.0}, {0.5, 0.0}};
  Graph g(n);
  for (const auto& [a, b] : edges) boost::add_edge(a, b, 1.0, g);
  std::vector<Point> position(n);
  const auto position_map = boost::make_iterator_property_map(position.begin(), boost::get(boost::vertex_index, g));
  boost::circle_graph_layout(g, position_map, static_cast<double>(n) / (2.0 * M_PI));
  if (n <= kMaxSpringBuses) {
    // The result is used whether or not the tolerance was met: it is still a fair drawing.
    (void)boost::kamada_kawai_spring_layout(g, position_map, boost::get(boost::edge_weight, g), Topology(),
                                            boost::edge_length(1.0), BoundedTolerance{{1e-4}, 0, 200 * n + 1000});
  }
  std::vector<DiagramPoint> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = {position[i][0], position[i][1]};
  // Principal axis horizontal: wide drawings fit the report's wide figure.
  double mx = 0, my = 0;
  for (const DiagramPoint& p : out) mx += p.x, my += p.y;
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, syy = 0, sxy = 0;
  for (const DiagramPoint& p : out) {
    sxx += (p.x - mx) * (p.x - mx);
    syy += (p.y - my) * (p.y - my);
    sxy += (p.x - mx) * (p.y - my);
  }
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const double c = std::cos(-angle), s = std::sin(-angle);
  for (DiagramPoint& p : out) {
    const double x = p.x - mx, y = p.y - my;
    p = {c * x - s * y, s * x + c * y};
  }
  return out;
}

}  // namespace

std::vector<DiagramPoint> layoutBuses(const std::vector<DiagramBus>& buses, const std::vector<DiagramLine>& lines) {
  const std::size_t n = buses.size();
  if (n == 0) return {};
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) index.emplace(buses[i].id, i);
  std::vector<std::vector<std::size_t>> adjacent(n);
  for (const DiagramLine& l : lines) {
    const auto a = index.find(l.from), b = index.find(l.to);
    if (a == index.end() || b == index.end() || a->second == b->second) continue;
    auto& na = adjacent[a->second];
    if (std::find(na.begin(), na.end(), b->second) != na.end()) continue;  // parallel lines: one spring
    na.push_back(b->second);
    adjacent[b->second].push_back(a->second);
  }
  // Components in bus order, laid out one beside the other.
  std::vector<int> component(n, -1);
  std::vector<DiagramPoint> out(n);
  double offset_x = 0.0;
  for (std::size_t start = 0; start < n; ++start) {
    if (component[start] >= 0) continue;
    std::vector<std::size_t> members{start};
    component[start] = static_cast<int>(start);
    for (std::size_t k = 0; k < members.size(); ++k)
      for (const std::size_t m : adjacent[members[k]])
        if (component[m] < 0) {
          component[m] = static_cast<int>(start);
          members.push_back(m);
        }
    std::sort(members.begin(), members.end());
    std::map<std::size_t, std::size_t> local;
    for (std::size_t k = 0; k < members.size(); ++k) local[members[k]] = k;
    std::vector<std::pair<std::size_t, std::size_t>> edges;
    for (const std::size_t a : members)
      for (const std::size_t b : adjacent[a])
        if (a < b) edges.emplace_back(local[a], local[b]);
    const std::vector<DiagramPoint> points = layoutComponent(members.size(), edges);
    double min_x = 0, max_x = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      min_x = k == 0 ? points[k].x : std::min(min_x, points[k].x);
      max_x = k == 0 ? points[k].x : std::max(max_x, points[k].x);
    }
    for (std::size_t k = 0; k < members.size(); ++k)
      out[members[k]] = {points[k].x - min_x + offset_x, points[k].y};
    offset_x += (max_x - min_x) + 1.0;
  }
  // Into [0, 1] x [0, 1], aspect kept, centred.
  double min_x = out[0].x, max_x = out[0].x, min_y = out[0].y, max_y = out[0].y;
  for (const DiagramPoint& p : out) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const double span = std::max({max_x - min_x, max_y - min_y, 1e-12});
  for (DiagramPoint& p : out) {
    p.x = 0.5 + (p.x - 0.5 * (min_x + max_x)) / span;
    p.y = 0.5 + (p.y - 0.5 * (min_y + max_y)) / span;
  }
  return out;
}

}  // namespace cedplan
