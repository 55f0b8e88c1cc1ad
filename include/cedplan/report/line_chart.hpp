#pragma once
// A line chart as inline SVG: several series against a common x axis (time), horizontal
// reference lines (±pmax, P_F), title, axis labels with units, and a legend below the plot.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cedplan/report/plot_axes.hpp"

namespace cedplan {

struct ChartSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;  // same length as x; non-finite samples break the line
  std::string color;
};

struct ChartReference {
  double y = 0.0;
  std::string label;  // drawn at the right end of the line; empty: no text
  std::string color;
  std::string dash = "6 4";
};

struct LineChartSpec {
  std::string id;  // unique in the document (element ids derive from it)
  std::string title;
  std::string x_label;  // with unit, e.g. "t (s)"
  std::string y_label;  // with unit, e.g. "Δω (rad/s)"
  double width = 560.0;
  double height = 260.0;  // title, plot and axes; the legend adds rows below
  std::vector<ChartSeries> series;
  std::vector<ChartReference> references;
  std::optional<AxisRange> y_range;  // fixed range (e.g. shared with the chart beside it)
  double min_y_span = 1e-9;          // see niceTicks
  std::vector<std::pair<std::string, std::string>> legend_notes;  // (dash pattern, text) entries
};

// Where the data lands: plot rectangle in pixels and the axes' ticks.
struct PlotArea {
  double left = 0.0, top = 0.0, width = 0.0, height = 0.0;
  AxisTicks x;
  AxisTicks y;
  [[nodiscard]] double toX(double value) const;
  [[nodiscard]] double toY(double value) const;
};

// The y extent of the series and references (for sharing a range between charts).
[[nodiscard]] std::optional<AxisRange> chartYExtent(const LineChartSpec& spec);
[[nodiscard]] PlotArea chartPlotArea(const LineChartSpec& spec);

// Pixel points of one series, split at non-finite samples and simplified (Ramer-Douglas-Peucker,
// `tolerance_px`): what each <polyline> of the series draws.
[[nodiscard]] std::vector<std::vector<std::pair<double, double>>> seriesPolylines(const PlotArea& area,
                                                                               const ChartSeries& series,
                                                                               double tolerance_px);

[[nodiscard]] std::string lineChartSvg(const LineChartSpec& spec);

// Colour i of a fixed qualitative palette (colour-blind aware, cycles after 10).
[[nodiscard]] std::string seriesColor(std::size_t i);

}  // namespace cedplan
