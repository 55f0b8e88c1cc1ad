#include "cedplan/report/network_diagram.hpp"

#include "cedplan/model/bus.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "cedplan/report/svg_writer.hpp"

namespace cedplan {

namespace {

constexpr double kBusRadius = 15.0;      // at most; smaller where buses are drawn closer
constexpr double kSmallestBusRadius = 5.0;
constexpr double kMargin = 70.0;         // room for the labels around the outermost buses
constexpr double kLegendHeight = 54.0;   // two rows of symbol legend under the drawing
constexpr std::size_t kLabelAllLinesUpTo = 16;  // beyond: only key lines and exceeded lines are labelled
                                                // (the bounds table and each line's tooltip have them all)

constexpr const char* kCutColor = "#c0392b";  // the other colours are in the style sheet

std::string boundsText(const DiagramLine& l) {
  std::string text = l.id + " · pmax " + formatSignificant(l.pmax, 3);
  if (l.lb && l.ub) text += " · [" + formatSignificant(*l.lb, 3) + ", " + formatSignificant(*l.ub, 3) + "]";
  return text;
}

// The bus symbol: shape by kind, centred at (x, y).
void busSymbol(SvgWriter& svg, DiagramBusKind kind, double x, double y, double r, const SvgAttributes& extra) {
  SvgAttributes a = extra;
  switch (kind) {
    case DiagramBusKind::Inverter:
      a.insert(a.begin(), {coordinate("cx", x), coordinate("cy", y), coordinate("r", r)});
      svg.element("circle", a);
      return;
    case DiagramBusKind::Storage:
      a.insert(a.begin(), {coordinate("x", x - r), coordinate("y", y - r), coordinate("width", 2 * r),
                           coordinate("height", 2 * r), coordinate("rx", 3)});
      svg.element("rect", a);
      return;
    case DiagramBusKind::Load: {  // a downward triangle: power goes out
      const std::string points = svgPoints({{x - r, y - 0.8 * r}, {x + r, y - 0.8 * r}, {x, y + r}});
      a.insert(a.begin(), {"points", points});
      svg.element("polygon", a);
      return;
    }
    case DiagramBusKind::Passive:
      a.insert(a.begin(), {coordinate("cx", x), coordinate("cy", y), coordinate("r", 0.6 * r)});
      svg.element("circle", a);
      return;
    case DiagramBusKind::Infinite: {  // a hexagon: the stiff grid
      std::vector<std::pair<double, double>> corners;
      for (int i = 0; i < 6; ++i)
        corners.emplace_back(x + 1.15 * r * std::cos(M_PI / 3 * i), y + 1.15 * r * std::sin(M_PI / 3 * i));
      a.insert(a.begin(), {"points", svgPoints(corners)});
      svg.element("polygon", a);
      return;
    }
  }
}

void legend(SvgWriter& svg, double top, double width, bool with_cut) {
  svg.open("g", {{"class", "diagram-legend"}});
  double x = 14.0;
  const double y = top + 16.0;
  const auto item = [&](const std::string& text) {
    svg.element("text", {coordinate("x", x + 16), coordinate("y", y + 4)}, text);
    x += 26.0 + 6.4 * static_cast<double>(text.size());
  };
  for (const DiagramBusKind kind : {DiagramBusKind::Inverter, DiagramBusKind::Storage, DiagramBusKind::Load,
                                    DiagramBusKind::Passive, DiagramBusKind::Infinite}) {
    busSymbol(svg, kind, x + 6, y, 7.0, {{"class", std::string("bus ") + toString(kind)}});
    item(kind == DiagramBusKind::Infinite ? "infinite bus" : toString(kind));
  }
  svg.element("circle", {coordinate("cx", x + 6), coordinate("cy", y), coordinate("r", 7), {"class", "bus inverter ced"}});
  item("CED inverter (σ: the line it enforces)");
  x = 14.0;
  const double y2 = y + 20.0;
  const auto line_item = [&](const std::string& css, const std::string& text, const std::string& dash = {}) {
    SvgAttributes a{coordinate("x1", x), coordinate("y1", y2), coordinate("x2", x + 22), coordinate("y2", y2),
                    {"class", css}};
    if (!dash.empty()) a.push_back({"stroke-dasharray", dash});
    svg.element("line", a);
    svg.element("text", {coordinate("x", x + 28), coordinate("y", y2 + 4)}, text);
    x += 40.0 + 6.4 * static_cast<double>(text.size());
  };
  line_item("line", "line: id · pmax · [lb, ub] bounds");
  line_item("line key", "key line");
  line_item("line exceeds", "bounds exceed pmax");
  if (with_cut) line_item("cut-line", "critical cut, side V_C shaded", "7 4");
  (void)width;
  svg.close();
}

}  // namespace

DiagramBusKind diagramBusKind(const std::string& file_kind, double pg_min, double pl_max) {
  const std::optional<BusKind> kind = parseEnum<BusKind>(file_kind);
  if (kind == BusKind::Infinite) return DiagramBusKind::Infinite;
  if (kind == BusKind::Network) return pl_max > 0.0 ? DiagramBusKind::Load : DiagramBusKind::Passive;
  return pg_min < 0.0 ? DiagramBusKind::Storage : DiagramBusKind::Inverter;
}

const char* loadingColor(double loading) {
  if (!(loading < 1.0)) return "#c62828";
  if (loading < 0.5) return "#2e7d32";
  if (loading < 0.8) return "#f9a825";
  return "#ef6c00";
}

std::string networkDiagramSvg(const NetworkDiagramSpec& spec) {
  const std::vector<DiagramPoint> layout = layoutBuses(spec.buses, spec.lines);
  const double area_w = spec.width - 2 * kMargin, area_h = spec.height - 2 * kMargin;
  // Uniform scale (layout coordinates are in [0, 1] with the aspect kept), centred.
  double min_x = 1, max_x = 0, min_y = 1, max_y = 0;
  for (const DiagramPoint& p : layout) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const double dx = std::max(max_x - min_x, 1e-9), dy = std::max(max_y - min_y, 1e-9);
  const double scale = std::min(area_w / dx, area_h / dy);
  std::map<std::string, DiagramPoint> at;
  for (std::size_t i = 0; i < spec.buses.size() && i < layout.size(); ++i)
    at[spec.buses[i].id] = {spec.width / 2 + (layout[i].x - 0.5 * (min_x + max_x)) * scale,
                            spec.height / 2 + (layout[i].y - 0.5 * (min_y + max_y)) * scale};

  // Symbols shrink with the closest pair of buses, so that a dense network stays legible.
  double closest = kBusRadius * 4;
  for (auto a = at.begin(); a != at.end(); ++a)
    for (auto b = std::next(a); b != at.end(); ++b)
      closest = std::min(closest, std::hypot(a->second.x - b->second.x, a->second.y - b->second.y));
  const double radius = std::clamp(0.3 * closest, kSmallestBusRadius, kBusRadius);

  SvgWriter svg(spec.width, spec.height + kLegendHeight, "network-diagram", spec.title);
  svg.element("text", {coordinate("x", 14), coordinate("y", 22), {"class", "chart-title"}}, spec.title);

  // Critical cut, below everything: the side V_C shaded (fat strokes along its inner lines and
  // discs at its buses, in one translucent group so overlaps do not darken).
  std::set<std::string> cut_buses, cut_lines;
  if (spec.cut) {
    cut_buses.insert(spec.cut->buses.begin(), spec.cut->buses.end());
    cut_lines.insert(spec.cut->lines.begin(), spec.cut->lines.end());
    svg.open("g", {{"class", "cut-side"}, {"opacity", "0.22"}, {"data-cut-buses", std::to_string(cut_buses.size())}});
    for (const DiagramLine& l : spec.lines) {
      if (!cut_buses.count(l.from) || !cut_buses.count(l.to) || !at.count(l.from) || !at.count(l.to)) continue;
      svg.element("line", {coordinate("x1", at[l.from].x), coordinate("y1", at[l.from].y), coordinate("x2", at[l.to].x),
                           coordinate("y2", at[l.to].y), {"stroke", kCutColor}, {"stroke-width", "52"},
                           {"stroke-linecap", "round"}});
    }
    for (const std::string& b : cut_buses)
      if (at.count(b))
        svg.element("circle", {coordinate("cx", at[b].x), coordinate("cy", at[b].y), coordinate("r", 28),
                               {"fill", kCutColor}, {"data-cut-bus", b}});
    svg.close();
  }

  const bool label_all = spec.label_lines && spec.lines.size() <= kLabelAllLinesUpTo;
  std::map<std::string, std::size_t> degree;
  for (const DiagramLine& l : spec.lines) ++degree[l.from], ++degree[l.to];
  svg.open("g", {{"class", "lines"}});
  for (std::size_t i = 0; i < spec.lines.size(); ++i) {
    const DiagramLine& l = spec.lines[i];
    if (!at.count(l.from) || !at.count(l.to)) continue;
    const DiagramPoint a = at[l.from], b = at[l.to];
    std::string css = "line";
    if (l.key) css += " key";
    if (!l.bounds_ok) css += " exceeds";
    svg.open("g", {{"id", spec.id + "-line-" + std::to_string(i)}, {"data-line", l.id}, {"class", "line-group"}});
    svg.title(boundsText(l) + (l.key ? " · key line" : "") + (l.bounds_ok ? "" : " · bounds exceed pmax"));
    if (l.loading) {
      svg.element("line", {coordinate("x1", a.x), coordinate("y1", a.y), coordinate("x2", b.x), coordinate("y2", b.y),
                           {"class", css}, {"data-loading", formatNumber(*l.loading, 4)},
                           {"style", std::string("stroke:") + loadingColor(*l.loading) + ";stroke-width:4"}});
    } else {
      svg.element("line", {coordinate("x1", a.x), coordinate("y1", a.y), coordinate("x2", b.x), coordinate("y2", b.y),
                           {"class", css}});
    }
    if (cut_lines.count(l.id)) {
      svg.element("line", {coordinate("x1", a.x), coordinate("y1", a.y), coordinate("x2", b.x), coordinate("y2", b.y),
                           {"class", "cut-line"}, {"stroke-dasharray", "7 4"}, {"data-cut-line", l.id}});
      // A bar across the line at its middle: where the cut separates the network.
      const double mx = 0.5 * (a.x + b.x), my = 0.5 * (a.y + b.y);
      const double len = std::max(std::hypot(b.x - a.x, b.y - a.y), 1e-9);
      const double nx = -(b.y - a.y) / len, ny = (b.x - a.x) / len;
      svg.element("line", {coordinate("x1", mx - 22 * nx), coordinate("y1", my - 22 * ny), coordinate("x2", mx + 22 * nx),
                           coordinate("y2", my + 22 * ny), {"class", "cut-bar"}});
    }
    if (label_all || (spec.label_lines && (l.key || !l.bounds_ok))) {
      // Label beside the line. Lines leaving a hub (ends of unequal degree) are labelled nearer
      // their outer end and all on the same turning side, so that labels at a hub do not pile up;
      // other lines on the side away from the drawing's centre.
      const std::size_t deg_a = degree[l.from], deg_b = degree[l.to];
      const DiagramPoint hub = deg_a >= deg_b ? a : b, rim = deg_a >= deg_b ? b : a;
      const double along = deg_a != deg_b && std::min(deg_a, deg_b) == 1 ? 0.62 : 0.5;  // toward a leaf
      const double mx = hub.x + along * (rim.x - hub.x), my = hub.y + along * (rim.y - hub.y);
      const double len = std::max(std::hypot(rim.x - hub.x, rim.y - hub.y), 1e-9);
      double nx = -(rim.y - hub.y) / len, ny = (rim.x - hub.x) / len;
      if (deg_a == deg_b && nx * (mx - spec.width / 2) + ny * (my - spec.height / 2) < 0) nx = -nx, ny = -ny;
      if (std::fabs(ny) < 0.2) ny = ny < 0 ? -0.2 : 0.2;  // keep text off a near-vertical line
      svg.element("text", {coordinate("x", mx + 12 * nx), coordinate("y", my + 12 * ny + 4),
                           {"text-anchor", nx < -0.3 ? "end" : nx > 0.3 ? "start" : "middle"},
                           {"class", std::string("line-label") + (l.key ? " key" : "") + (l.bounds_ok ? "" : " exceeds")}},
                  boundsText(l));
    }
    svg.close();
  }
  svg.close();

  svg.open("g", {{"class", "buses"}});
  for (std::size_t i = 0; i < spec.buses.size(); ++i) {
    const DiagramBus& bus = spec.buses[i];
    if (!at.count(bus.id)) continue;
    const DiagramPoint p = at[bus.id];
    svg.open("g", {{"id", spec.id + "-bus-" + std::to_string(i)}, {"data-bus", bus.id}, {"data-kind", toString(bus.kind)},
                   {"class", "bus-group"}});
    std::string tip = "bus " + bus.id + " · " + toString(bus.kind);
    if (bus.ced)
      tip += " · CED inverter enforcing line " + bus.ced_line + " (σ = " + bus.sigma + ", γMax " +
             formatSignificant(bus.gamma_max, 4) + ")";
    svg.title(tip);
    busSymbol(svg, bus.kind, p.x, p.y, radius,
              {{"class", std::string("bus ") + toString(bus.kind) + (bus.ced ? " ced" : "")}});
    const bool inside = bus.id.size() <= 3 && bus.kind != DiagramBusKind::Passive && radius >= 11.0;
    svg.element("text", {coordinate("x", inside ? p.x : p.x + radius + 2), coordinate("y", inside ? p.y + 4 : p.y - radius),
                         {"text-anchor", inside ? "middle" : "start"},
                         {"class", inside ? "bus-label" : "bus-label outside"}},
                bus.id);
    if (bus.ced)
      svg.element("text", {coordinate("x", p.x), coordinate("y", p.y + radius + 16), {"text-anchor", "middle"},
                           {"class", "ced-label"}},
                  "CED σ=" + bus.sigma + " γMax " + formatSignificant(bus.gamma_max, 3));
    svg.close();
  }
  svg.close();

  if (spec.cut && !spec.cut->caption.empty()) {
    // Wrapped at word boundaries to the drawing's width (about 6.2 px per character).
    const std::size_t per_line = static_cast<std::size_t>(std::max(20.0, (spec.width - 28) / 6.2));
    std::vector<std::string> rows{""};
    std::size_t start = 0;
    const std::string& caption = spec.cut->caption;
    while (start < caption.size()) {
      std::size_t end = caption.find(' ', start);
      if (end == std::string::npos) end = caption.size();
      const std::string word = caption.substr(start, end - start);
      if (!rows.back().empty() && rows.back().size() + 1 + word.size() > per_line) rows.emplace_back();
      rows.back() += (rows.back().empty() ? "" : " ") + word;
      start = end + 1;
    }
    for (std::size_t r = 0; r < rows.size(); ++r)
      svg.element("text", {coordinate("x", 14), coordinate("y", spec.height - 8 - 15.0 * static_cast<double>(rows.size() - 1 - r)),
                           {"class", "cut-caption"}},
                  rows[r]);
  }
  legend(svg, spec.height, spec.width, spec.cut.has_value());
  return svg.finish();
}

}  // namespace cedplan
