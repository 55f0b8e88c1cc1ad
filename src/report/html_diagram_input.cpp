#include "html_diagram_input.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cedplan/report/svg_writer.hpp"

namespace cedplan::html {

namespace {

DiagramBus busEntry(std::string id, DiagramBusKind kind) {
  DiagramBus bus;
  bus.id = std::move(id);
  bus.kind = kind;
  return bus;
}

DiagramLine lineEntry(const Json& l) {
  DiagramLine line;
  line.id = text(l, "id");
  line.from = text(l, "from");
  line.to = text(l, "to");
  line.pmax = number(l, "pmax");
  return line;
}

}  // namespace

NetworkDiagramSpec diagramFromReport(const Json& report, const std::string& id, const std::string& title) {
  NetworkDiagramSpec spec;
  spec.id = id;
  spec.title = title;
  const Json& topology = member(report, "topology");
  const Json& design = member(report, "design");
  if (member(topology, "buses").is_array()) {
    for (const Json& b : member(topology, "buses"))
      spec.buses.push_back(busEntry(text(b, "id"), diagramBusKind(text(b, "kind"), number(b, "pg_min"), number(b, "pl_max"))));
    for (const Json& l : member(topology, "lines"))
      spec.lines.push_back(lineEntry(l));
  } else {
    // Older reports: lines from the design's bounds, bus kinds from a plain droop run.
    const Json& scenarios = member(report, "scenarios");
    if (scenarios.is_array() && !scenarios.empty())
      for (const Json& b : member(member(scenarios[0], "droop"), "buses"))
        spec.buses.push_back(busEntry(text(b, "id"), diagramBusKind(text(b, "kind"), 0.0, 0.0)));
    for (const Json& l : member(design, "bounds"))
      spec.lines.push_back(lineEntry(l));
  }
  const Json& bounds = member(design, "bounds");
  const std::vector<std::string> key = strings(member(design, "key_lines"));
  for (DiagramLine& line : spec.lines) {
    line.key = std::find(key.begin(), key.end(), line.id) != key.end();
    if (!bounds.is_array()) continue;
    for (const Json& b : bounds) {
      if (text(b, "id") != line.id) continue;
      const double lb = number(b, "lb"), ub = number(b, "ub");
      if (!std::isnan(lb)) line.lb = lb;
      if (!std::isnan(ub)) line.ub = ub;
      line.bounds_ok = flag(b, "ok", true);
    }
  }
  const Json& configuration = member(report, "configuration");
  if (configuration.is_array()) {
    for (const Json& c : configuration) {
      for (DiagramBus& bus : spec.buses) {
        if (bus.id != text(c, "bus")) continue;
        if (text(c, "law") == "all_incident") {
          bus.ced = true;  // every incident line: no single sigma; the barrier gain is unbounded
          bus.ced_line = "(every incident line)";
          bus.sigma = "-";
          bus.gamma_max = std::numeric_limits<double>::infinity();
        } else {
          bus.ced = true;
          bus.ced_line = text(c, "line");
          bus.sigma = otherEnd(spec, bus.ced_line, bus.id);
          bus.gamma_max = number(c, "gamma_max");
        }
      }
    }
  }
  return spec;
}

std::optional<DiagramCut> criticalCut(const Json& scenario) {
  const Json& t = member(scenario, "theorem_3_1");
  const Json& cut = member(t, "critical_cut");
  if (!cut.is_object()) return std::nullopt;
  DiagramCut out;
  out.buses = strings(member(cut, "buses"));
  out.lines = strings(member(cut, "lines"));
  if (out.buses.empty()) return std::nullopt;
  std::string side;
  for (const std::string& b : out.buses) side += (side.empty() ? "" : ", ") + b;
  std::string crossing;
  for (const std::string& l : out.lines) crossing += (crossing.empty() ? "" : ", ") + l;
  const bool excluded = flag(t, "equilibrium_excluded");
  out.caption = "Theorem 3.1 critical cut V_C = {" + side + "} via " + crossing + ": |ΔP_C| = " +
                formatSignificant(std::fabs(number(cut, "imbalance")), 4) + (excluded ? " > " : " ≤ ") +
                "capacity " + formatSignificant(number(cut, "capacity"), 4) + " p.u., loadability λ* = " +
                formatSignificant(number(t, "loadability"), 4) +
                (excluded ? ": no equilibrium, plain droop cannot synchronize" : "");
  return out;
}

std::string otherEnd(const NetworkDiagramSpec& diagram, const std::string& line, const std::string& bus) {
  for (const DiagramLine& l : diagram.lines)
    if (l.id == line) return l.from == bus ? l.to : l.from;
  return "?";
}

}  // namespace cedplan::html
