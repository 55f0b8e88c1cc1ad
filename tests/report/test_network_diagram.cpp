// network_diagram: layout properties and the drawing's elements for the six-bus radial network.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "cedplan/report/network_diagram.hpp"

using namespace cedplan;

namespace {

DiagramBus bus(const std::string& id, DiagramBusKind kind = DiagramBusKind::Inverter) {
  DiagramBus b;
  b.id = id;
  b.kind = kind;
  return b;
}

DiagramLine line(const std::string& from, const std::string& to, double pmax = 1.5) {
  DiagramLine l;
  l.id = from + "-" + to;
  l.from = from;
  l.to = to;
  l.pmax = pmax;
  l.lb = -1.0;
  l.ub = 1.0;
  return l;
}

// examples/six_bus_radial.yaml as designed: key line 3-4, CED inverters at 3 and 4 (symmetric).
NetworkDiagramSpec sixBusRadial() {
  NetworkDiagramSpec spec;
  spec.id = "d";
  spec.title = "six-bus radial";
  for (const char* id : {"1", "2", "3", "4", "5", "6"}) spec.buses.push_back(bus(id));
  spec.buses[2].kind = spec.buses[3].kind = DiagramBusKind::Storage;  // pg_min = -1
  spec.lines = {line("1", "3"), line("2", "3"), line("3", "4", 1.0), line("4", "5"), line("4", "6")};
  spec.lines[2].key = true;
  for (const auto& [k, sigma] : {std::pair{2, "4"}, std::pair{3, "3"}}) {
    spec.buses[k].ced = true;
    spec.buses[k].sigma = sigma;
    spec.buses[k].ced_line = "3-4";
    spec.buses[k].gamma_max = 5.5;
  }
  return spec;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

double distance(const DiagramPoint& a, const DiagramPoint& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The opening tag of the element group carrying data-<what>="<id>".
std::string groupOf(const std::string& svg, const std::string& what, const std::string& id) {
  const std::size_t at = svg.find("data-" + what + "=\"" + id + "\"");
  if (at == std::string::npos) return {};
  const std::size_t end = svg.find("</g>", at);
  return svg.substr(at, end - at);
}

}  // namespace

TEST_CASE("layout: one bus in the centre, two side by side, the same result every time", "[report][diagram]") {
  const auto one = layoutBuses({bus("a")}, {});
  REQUIRE(one.size() == 1);
  CHECK(one[0].x == Approx(0.5).margin(1e-12));
  CHECK(one[0].y == Approx(0.5).margin(1e-12));
  const auto two = layoutBuses({bus("a"), bus("b")}, {line("a", "b")});
  REQUIRE(two.size() == 2);
  CHECK(two[0].y == Approx(two[1].y).margin(1e-12));
  CHECK(distance(two[0], two[1]) == Approx(1.0).margin(1e-12));  // aspect kept: the span is 1
  CHECK(layoutBuses({}, {}).empty());
  const NetworkDiagramSpec six = sixBusRadial();
  const auto first = layoutBuses(six.buses, six.lines);
  const auto again = layoutBuses(six.buses, six.lines);
  for (std::size_t i = 0; i < first.size(); ++i) {
    CHECK(first[i].x == again[i].x);
    CHECK(first[i].y == again[i].y);
    CHECK(first[i].x >= -1e-12);
    CHECK(first[i].x <= 1 + 1e-12);
    CHECK(first[i].y >= -1e-12);
    CHECK(first[i].y <= 1 + 1e-12);
  }
}

TEST_CASE("layout: Kamada-Kawai keeps graph distances (six-bus radial)", "[report][diagram]") {
  const NetworkDiagramSpec six = sixBusRadial();
  const auto p = layoutBuses(six.buses, six.lines);
  // Graph distances: d(1,3) = 1, d(1,4) = 2, d(1,5) = 3. The spring layout's drawn distances
  // grow with them (ratios within a factor 1.5 of the graph's for this small tree).
  const double d13 = distance(p[0], p[2]), d14 = distance(p[0], p[3]), d15 = distance(p[0], p[4]);
  CHECK(d14 / d13 > 2.0 / 1.5);
  CHECK(d15 / d13 > 3.0 / 1.5);
  CHECK(d15 / d13 < 3.0 * 1.5);
  // The mirror symmetry of the network: buses 3 and 4 are both centres of a star of three.
  CHECK(distance(p[0], p[2]) == Approx(distance(p[4], p[3])).epsilon(0.1));
  // Bus 3's neighbours are at about the same distance from it.
  CHECK(distance(p[0], p[2]) == Approx(distance(p[1], p[2])).epsilon(0.1));
}

TEST_CASE("layout: components side by side, lines to unknown buses ignored", "[report][diagram]") {
  const auto p = layoutBuses({bus("a"), bus("b"), bus("c"), bus("d")},
                             {line("a", "b"), line("c", "d"), line("a", "zz"), line("c", "c")});
  REQUIRE(p.size() == 4);
  CHECK(std::max(p[0].x, p[1].x) < std::min(p[2].x, p[3].x));  // {a, b} left of {c, d}
}

TEST_CASE("diagram: one element per bus and per line, with their ids and kinds", "[report][diagram]") {
  const std::string svg = networkDiagramSvg(sixBusRadial());
  for (const char* id : {"1", "2", "3", "4", "5", "6"}) CHECK(count(svg, "data-bus=\"" + std::string(id) + "\"") == 1);
  for (const char* id : {"1-3", "2-3", "3-4", "4-5", "4-6"}) CHECK(count(svg, "data-line=\"" + std::string(id) + "\"") == 1);
  CHECK(count(svg, "class=\"bus-group\"") == 6);
  CHECK(count(svg, "class=\"line-group\"") == 5);
  CHECK(groupOf(svg, "bus", "3").find("data-kind=\"storage\"") != std::string::npos);
  CHECK(groupOf(svg, "bus", "1").find("data-kind=\"inverter\"") != std::string::npos);
  // Labels: id, pmax and bounds.
  CHECK(svg.find(">1-3 · pmax 1.5 · [-1, 1]</text>") != std::string::npos);
  CHECK(svg.find(">3-4 · pmax 1 · [-1, 1]</text>") != std::string::npos);
  CHECK(networkDiagramSvg(sixBusRadial()) == svg);  // byte-identical
}

TEST_CASE("diagram: the key line and the CED inverters with sigma are highlighted", "[report][diagram]") {
  const std::string svg = networkDiagramSvg(sixBusRadial());
  CHECK(groupOf(svg, "line", "3-4").find("class=\"line key\"") != std::string::npos);
  CHECK(groupOf(svg, "line", "1-3").find("class=\"line\"") != std::string::npos);
  CHECK(groupOf(svg, "line", "1-3").find("key") == std::string::npos);
  CHECK(groupOf(svg, "bus", "3").find("bus storage ced") != std::string::npos);
  CHECK(groupOf(svg, "bus", "3").find(">CED σ=4 γMax 5.5</text>") != std::string::npos);
  CHECK(groupOf(svg, "bus", "4").find(">CED σ=3 γMax 5.5</text>") != std::string::npos);
  CHECK(groupOf(svg, "bus", "1").find("ced") == std::string::npos);
  CHECK(count(svg, "data-cut-") == 0);  // no cut asked for
}

TEST_CASE("diagram: bounds beyond pmax are marked", "[report][diagram]") {
  NetworkDiagramSpec spec = sixBusRadial();
  spec.lines[2].key = false;
  spec.lines[2].bounds_ok = false;  // Table 5.2: without key lines 3-4 can carry 3 > pmax = 1
  spec.lines[2].lb = -3.0;
  spec.lines[2].ub = 3.0;
  const std::string svg = networkDiagramSvg(spec);
  CHECK(groupOf(svg, "line", "3-4").find("class=\"line exceeds\"") != std::string::npos);
  CHECK(svg.find(">3-4 · pmax 1 · [-3, 3]</text>") != std::string::npos);
}

TEST_CASE("diagram: the critical cut {1, 2, 3} via 3-4 is drawn", "[report][diagram]") {
  NetworkDiagramSpec spec = sixBusRadial();
  spec.cut = DiagramCut{{"1", "2", "3"}, {"3-4"}, "critical cut"};
  const std::string svg = networkDiagramSvg(spec);
  CHECK(count(svg, "data-cut-bus=") == 3);
  for (const char* b : {"1", "2", "3"}) CHECK(count(svg, "data-cut-bus=\"" + std::string(b) + "\"") == 1);
  CHECK(count(svg, "data-cut-line=") == 1);
  CHECK(groupOf(svg, "line", "3-4").find("data-cut-line=\"3-4\"") != std::string::npos);
  CHECK(svg.find("class=\"cut-bar\"") != std::string::npos);
  CHECK(svg.find(">critical cut</text>") != std::string::npos);
}

TEST_CASE("diagramBusKind: storage sinks, a network bus with load is a load bus", "[report][diagram]") {
  CHECK(diagramBusKind("inverter", 0.0, 1.0) == DiagramBusKind::Inverter);
  CHECK(diagramBusKind("inverter", -1.0, 4.0) == DiagramBusKind::Storage);
  CHECK(diagramBusKind("network", 0.0, 2.5) == DiagramBusKind::Load);
  CHECK(diagramBusKind("network", 0.0, 0.0) == DiagramBusKind::Passive);
  CHECK(diagramBusKind("infinite", -INFINITY, 0.0) == DiagramBusKind::Infinite);
}
