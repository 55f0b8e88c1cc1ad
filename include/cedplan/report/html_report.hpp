#pragma once
// The HTML report of `cedplan run --html` / `cedplan report`: one self-contained file (inline
// CSS and SVG, no script, no URL) built from the run report JSON. Sections: verdict box, network
// diagram, bounds table, search result, configuration (τ, γMax, ε, ratings), every scenario in a
// table, and the chosen scenarios plotted under CED and plain droop side by side. The same
// report gives the same bytes.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace cedplan {

struct HtmlReportOptions {
  std::size_t plotted_scenarios = 8;  // file scenarios and the worst few; all are in the table
  std::size_t series_per_chart = 12;  // the most varying series of a chart; the rest are counted
};

// Why `document` is not a run report (nullopt when it is one): the HTML builder's input check.
[[nodiscard]] std::optional<std::string> notARunReport(const nlohmann::ordered_json& document);

// Whether any scenario of the run report carries time series (`run --series`).
[[nodiscard]] bool runReportHasSeries(const nlohmann::ordered_json& run_report);

[[nodiscard]] std::string htmlReport(const nlohmann::ordered_json& run_report, const HtmlReportOptions& options = {});

}  // namespace cedplan
