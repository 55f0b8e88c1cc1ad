// line_chart: a known series mapped to pixels by hand, breaks at non-finite samples, references.
#include <catch2/catch.hpp>
#include <limits>
#include <regex>

#include "cedplan/report/line_chart.hpp"

using namespace cedplan;

namespace {
// Plot rectangle of a 560 x 260 chart: left 66, top 30, width 560 - 66 - 18 = 476,
// height 260 - 30 - 42 = 188 (margins of line_chart.cpp).
LineChartSpec triangleChart() {
  LineChartSpec spec;
  spec.id = "c";
  spec.title = "Line flows P, CED";
  spec.x_label = "t (s)";
  spec.y_label = "P (p.u.)";
  spec.series.push_back({"3-4", {0.0, 5.0, 10.0}, {0.0, 1.0, 0.0}, "#e15759"});
  return spec;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("a triangle series lands on the pixels worked by hand", "[report][chart]") {
  const LineChartSpec spec = triangleChart();
  const PlotArea area = chartPlotArea(spec);
  CHECK(area.left == 66.0);
  CHECK(area.top == 30.0);
  CHECK(area.width == 476.0);
  CHECK(area.height == 188.0);
  // x: [0, 10] (time axes end at the data); y: [0, 1] in steps of 0.2.
  // (0, 0) -> (66, 30 + 188) = (66, 218); (5, 1) -> (66 + 238, 30) = (304, 30); (10, 0) -> (542, 218).
  const auto lines = seriesPolylines(area, spec.series[0], 0.25);
  REQUIRE(lines.size() == 1);
  REQUIRE(lines[0].size() == 3);
  CHECK(lines[0][0].first == Approx(66.0).margin(1e-9));
  CHECK(lines[0][0].second == Approx(218.0).margin(1e-9));
  CHECK(lines[0][1].first == Approx(304.0).margin(1e-9));
  CHECK(lines[0][1].second == Approx(30.0).margin(1e-9));
  CHECK(lines[0][2].first == Approx(542.0).margin(1e-9));
  CHECK(lines[0][2].second == Approx(218.0).margin(1e-9));
  const std::string svg = lineChartSvg(spec);
  CHECK(svg.find("points=\"66,218 304,30 542,218\"") != std::string::npos);
  CHECK(svg.find(">t (s)</text>") != std::string::npos);
  CHECK(svg.find(">P (p.u.)</text>") != std::string::npos);
  CHECK(svg.find(">Line flows P, CED</text>") != std::string::npos);
  CHECK(svg.find("data-drawn-points=\"3\"") != std::string::npos);
}

TEST_CASE("collinear samples are simplified away, corners kept", "[report][chart]") {
  LineChartSpec spec = triangleChart();
  spec.series[0] = {"flat", {0, 1, 2, 3, 4, 10}, {0, 0, 0, 0, 0, 1}, "#000"};
  const auto lines = seriesPolylines(chartPlotArea(spec), spec.series[0], 0.25);
  REQUIRE(lines.size() == 1);
  // (0..4, 0) lie on one segment: kept are its ends (0, 0), (4, 0) and the last point.
  REQUIRE(lines[0].size() == 3);
  CHECK(lines[0][1].first == Approx(66.0 + 476.0 * 0.4).margin(1e-9));
}

TEST_CASE("a non-finite sample breaks the line; a lone point is not drawn", "[report][chart]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LineChartSpec spec = triangleChart();
  spec.series[0] = {"gap", {0, 1, 2, 3, 4}, {0, nan, 1, 2, std::numeric_limits<double>::infinity()}, "#000"};
  const auto lines = seriesPolylines(chartPlotArea(spec), spec.series[0], 0.25);
  REQUIRE(lines.size() == 1);  // {0} alone is dropped, {2, 3} drawn, inf ends it
  CHECK(lines[0].size() == 2);
}

TEST_CASE("references widen the y range and are drawn with their labels", "[report][chart]") {
  LineChartSpec spec = triangleChart();
  spec.references.push_back({1.5, "+pmax 1-3", "#6b7280"});
  spec.references.push_back({-1.5, "−pmax 1-3", "#6b7280"});
  const auto extent = chartYExtent(spec);
  REQUIRE(extent);
  CHECK(extent->min == -1.5);
  CHECK(extent->max == 1.5);
  const PlotArea area = chartPlotArea(spec);
  CHECK(area.y.min == Approx(-2.0).epsilon(1e-12));  // 3/5 = 0.6 -> 1; [-2, 2]
  CHECK(area.y.max == Approx(2.0).epsilon(1e-12));
  const std::string svg = lineChartSvg(spec);
  CHECK(count(svg, "class=\"reference\"") == 2);
  CHECK(svg.find(">+pmax 1-3</text>") != std::string::npos);
}

TEST_CASE("the legend names every series and note; an empty chart says so", "[report][chart]") {
  LineChartSpec spec = triangleChart();
  spec.series.push_back({"4-5", {0, 10}, {0.5, 0.5}, "#4e79a7"});
  spec.legend_notes.push_back({"6 4", "±pmax of the lines named"});
  const std::string svg = lineChartSvg(spec);
  CHECK(svg.find(">3-4</text>") != std::string::npos);
  CHECK(svg.find(">4-5</text>") != std::string::npos);
  CHECK(svg.find(">±pmax of the lines named</text>") != std::string::npos);
  CHECK(count(svg, "<polyline") == 2);
  LineChartSpec empty = triangleChart();
  empty.series.clear();
  CHECK(lineChartSvg(empty).find(">no data</text>") != std::string::npos);
  CHECK(lineChartSvg(spec) == svg);  // same input, same bytes
}
