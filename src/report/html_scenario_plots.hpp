#pragma once
// Per scenario, CED and plain droop side by side: bus frequencies Δω, line flows with ±pmax,
// inverter powers P_G with their P_F references, and γ of each CED line (the dissertation's
// Figures 4.3-4.8 and 6.7-6.11 for this network). Which scenarios are drawn in full.
#include <string>
#include <vector>

#include "cedplan/report/network_diagram.hpp"
#include "html_json_access.hpp"

namespace cedplan::html {

struct PlottedScenario {
  std::size_t index = 0;  // in the report's scenarios[]
  std::string why;        // "from the network file", "largest |P|/pmax under CED", …
};

// The file's scenarios, then CED failures, the worst line loadings under CED, CED inverters
// leaving their rating and plain droop losses: at most `limit`, in that order, no repeats, and
// only scenarios kept in full (isSummary false).
[[nodiscard]] std::vector<PlottedScenario> chooseScenarios(const Json& run_report, std::size_t limit);

// Whether a scenario entry of a summary report holds its runs' summaries only (report/run_detail.hpp).
[[nodiscard]] bool isSummary(const Json& scenario);

// max |P|/pmax over the lines of one run (its `worst_line` for a run's summary) (a scenario's "ced" or "droop" entry), and its line.
struct LineLoading {
  double ratio = 0.0;
  std::string line;
};
[[nodiscard]] LineLoading worstLoading(const Json& run);

// Whether the scenario entries carry time series.
[[nodiscard]] bool hasSeries(const Json& scenario);

struct PlotLimits {
  std::size_t series_per_chart = 12;  // beyond: the most varying series, the rest named
};

// The HTML of one scenario's figure block (heading, facts, cut diagram, the chart grid).
[[nodiscard]] std::string scenarioSection(const Json& scenario, const PlottedScenario& plotted,
                                          const NetworkDiagramSpec& diagram, const PlotLimits& limits);

}  // namespace cedplan::html
