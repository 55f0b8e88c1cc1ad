#include "cedplan/report/line_chart.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "cedplan/report/svg_writer.hpp"

namespace cedplan {

namespace {

constexpr double kMarginLeft = 66.0;   // y tick labels and the rotated y label
constexpr double kMarginRight = 18.0;
constexpr double kMarginTop = 30.0;    // title
constexpr double kMarginBottom = 42.0; // x tick labels and the x label
constexpr double kLegendRow = 18.0;
constexpr double kCharWidth = 6.6;     // of the 11 px legend font, to wrap legend rows
constexpr double kSimplifyTolerancePx = 0.25;

using Points = std::vector<std::pair<double, double>>;

// Ramer-Douglas-Peucker: keep the points farther than `tolerance` from the chord of their span.
Points simplify(const Points& points, double tolerance) {
  if (points.size() <= 2) return points;
  std::vector<bool> keep(points.size(), false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, points.size() - 1}};
  while (!spans.empty()) {
    const auto [first, last] = spans.back();
    spans.pop_back();
    const auto [x0, y0] = points[first];
    const auto [x1, y1] = points[last];
    const double dx = x1 - x0, dy = y1 - y0;
    const double length = std::hypot(dx, dy);
    double worst = -1.0;
    std::size_t worst_index = first;
    for (std::size_t i = first + 1; i < last; ++i) {
      const auto [x, y] = points[i];
      const double d = length > 0.0 ? std::fabs(dy * (x - x0) - dx * (y - y0)) / length : std::hypot(x - x0, y - y0);
      if (d > worst) {
        worst = d;
        worst_index = i;
      }
    }
    if (worst > tolerance) {
      keep[worst_index] = true;
      spans.push_back({first, worst_index});
      spans.push_back({worst_index, last});
    }
  }
  Points out;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (keep[i]) out.push_back(points[i]);
  return out;
}

struct LegendEntry {
  std::string color;
  std::string dash;
  std::string text;
};

std::vector<LegendEntry> legendEntries(const LineChartSpec& spec) {
  std::vector<LegendEntry> entries;
  for (const ChartSeries& s : spec.series) entries.push_back({s.color, "", s.label});
  for (const auto& [dash, text] : spec.legend_notes) entries.push_back({"#555555", dash, text});
  return entries;
}

// Legend rows: entries placed left to right, wrapped at the chart width.
std::vector<std::vector<std::pair<double, LegendEntry>>> legendRows(const LineChartSpec& spec) {
  std::vector<std::vector<std::pair<double, LegendEntry>>> rows;
  double x = kMarginLeft;
  for (const LegendEntry& e : legendEntries(spec)) {
    const double w = 26.0 + kCharWidth * static_cast<double>(e.text.size()) + 14.0;
    if (rows.empty() || (x + w > spec.width - kMarginRight && x > kMarginLeft)) {
      rows.emplace_back();
      x = kMarginLeft;
    }
    rows.back().push_back({x, e});
    x += w;
  }
  return rows;
}

}  // namespace

double PlotArea::toX(double value) const {
  return left + (value - x.min) / (x.max - x.min) * width;
}

double PlotArea::toY(double value) const {
  return top + (y.max - value) / (y.max - y.min) * height;
}

std::optional<AxisRange> chartYExtent(const LineChartSpec& spec) {
  std::optional<AxisRange> extent;
  for (const ChartSeries& s : spec.series) extent = unite(extent, finiteExtent(s.y));
  for (const ChartReference& r : spec.references) extent = unite(extent, finiteExtent(std::span(&r.y, 1)));
  return extent;
}

PlotArea chartPlotArea(const LineChartSpec& spec) {
  PlotArea area;
  area.left = kMarginLeft;
  area.top = kMarginTop;
  area.width = std::max(10.0, spec.width - kMarginLeft - kMarginRight);
  area.height = std::max(10.0, spec.height - kMarginTop - kMarginBottom);
  std::optional<AxisRange> x_extent;
  for (const ChartSeries& s : spec.series) x_extent = unite(x_extent, finiteExtent(s.x));
  area.x = niceTicks(x_extent, 1e-9, 6);
  // Time axes end at the data: t = 0 to the end, not to the next nice step.
  if (x_extent && x_extent->max > x_extent->min) {
    area.x.min = x_extent->min;
    area.x.max = x_extent->max;
    std::erase_if(area.x.values, [&](double v) { return v < x_extent->min - 1e-9 * area.x.step ||
                                                         v > x_extent->max + 1e-9 * area.x.step; });
  }
  area.y = niceTicks(spec.y_range ? spec.y_range : chartYExtent(spec), spec.min_y_span, 5);
  return area;
}

std::vector<Points> seriesPolylines(const PlotArea& area, const ChartSeries& series, double tolerance_px) {
  std::vector<Points> lines;
  Points current;
  const std::size_t n = std::min(series.x.size(), series.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double x = series.x[i], y = series.y[i];
    if (!std::isfinite(x) || !std::isfinite(y)) {
      if (current.size() > 1) lines.push_back(simplify(current, tolerance_px));
      current.clear();
      continue;
    }
    current.emplace_back(area.toX(x), area.toY(y));
  }
  if (current.size() > 1) lines.push_back(simplify(current, tolerance_px));
  return lines;
}

std::string lineChartSvg(const LineChartSpec& spec) {
  const PlotArea area = chartPlotArea(spec);
  const auto legend = legendRows(spec);
  const double total_height = spec.height + kLegendRow * static_cast<double>(legend.size()) + 4.0;
  SvgWriter svg(spec.width, total_height, "chart", spec.title);
  const double right = area.left + area.width, bottom = area.top + area.height;

  svg.element("text", {coordinate("x", area.left), coordinate("y", 18), {"class", "chart-title"}}, spec.title);
  // Grid and tick labels.
  svg.open("g", {{"class", "grid"}});
  for (const double v : area.y.values) {
    const double y = area.toY(v);
    svg.element("line", {coordinate("x1", area.left), coordinate("y1", y), coordinate("x2", right), coordinate("y2", y)});
  }
  for (const double v : area.x.values) {
    const double x = area.toX(v);
    svg.element("line", {coordinate("x1", x), coordinate("y1", area.top), coordinate("x2", x), coordinate("y2", bottom)});
  }
  svg.close();
  svg.open("g", {{"class", "ticks"}});
  for (const double v : area.y.values)
    svg.element("text", {coordinate("x", area.left - 6), coordinate("y", area.toY(v) + 4), {"text-anchor", "end"}},
                tickLabel(v, area.y));
  for (const double v : area.x.values)
    svg.element("text", {coordinate("x", area.toX(v)), coordinate("y", bottom + 16), {"text-anchor", "middle"}},
                tickLabel(v, area.x));
  svg.close();
  svg.element("text", {coordinate("x", area.left + area.width / 2), coordinate("y", bottom + 34),
                       {"text-anchor", "middle"}, {"class", "axis-label"}},
              spec.x_label);
  const double y_mid = area.top + area.height / 2;
  svg.element("text", {coordinate("x", 16), coordinate("y", y_mid), {"text-anchor", "middle"}, {"class", "axis-label"},
                       {"transform", "rotate(-90 16 " + formatNumber(y_mid, 1) + ")"}},
              spec.y_label);

  const std::string clip_id = spec.id + "-clip";
  svg.open("clipPath", {{"id", clip_id}});
  svg.element("rect", {coordinate("x", area.left), coordinate("y", area.top), coordinate("width", area.width),
                       coordinate("height", area.height)});
  svg.close();
  svg.open("g", {{"clip-path", "url(#" + clip_id + ")"}});
  for (const ChartReference& r : spec.references) {
    if (!std::isfinite(r.y)) continue;
    const double y = area.toY(r.y);
    svg.element("line", {coordinate("x1", area.left), coordinate("y1", y), coordinate("x2", right), coordinate("y2", y),
                         {"class", "reference"}, {"stroke", r.color}, {"stroke-dasharray", r.dash}});
    if (!r.label.empty())
      // Above the line, or below it where the line runs along the top of the plot.
      svg.element("text", {coordinate("x", right - 4), coordinate("y", y - 3 < area.top + 10 ? y + 11 : y - 3),
                           {"text-anchor", "end"},
                           {"class", "reference-label"}, {"fill", r.color}},
                  r.label);
  }
  std::size_t drawn_points = 0;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const ChartSeries& s = spec.series[i];
    for (const Points& line : seriesPolylines(area, s, kSimplifyTolerancePx)) {
      drawn_points += line.size();
      svg.element("polyline", {{"class", "series"}, {"stroke", s.color}, {"data-series", s.label},
                               {"points", svgPoints(line)}});
    }
  }
  svg.close();
  svg.element("rect", {coordinate("x", area.left), coordinate("y", area.top), coordinate("width", area.width),
                       coordinate("height", area.height), {"class", "frame"},
                       {"data-drawn-points", std::to_string(drawn_points)}});
  if (spec.series.empty())
    svg.element("text", {coordinate("x", area.left + area.width / 2), coordinate("y", y_mid), {"text-anchor", "middle"},
                         {"class", "no-data"}},
                "no data");

  svg.open("g", {{"class", "legend"}});
  for (std::size_t row = 0; row < legend.size(); ++row) {
    const double y = spec.height + kLegendRow * static_cast<double>(row) + 4.0;
    for (const auto& [x, e] : legend[row]) {
      SvgAttributes swatch{coordinate("x1", x), coordinate("y1", y), coordinate("x2", x + 20), coordinate("y2", y),
                           {"stroke", e.color}};
      if (!e.dash.empty()) swatch.push_back({"stroke-dasharray", e.dash});
      svg.element("line", swatch);
      svg.element("text", {coordinate("x", x + 25), coordinate("y", y + 4)}, e.text);
    }
  }
  svg.close();
  return svg.finish();
}

std::string seriesColor(std::size_t i) {
  static constexpr std::array<const char*, 10> kPalette{"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                                         "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
  return kPalette[i % kPalette.size()];
}

}  // namespace cedplan
