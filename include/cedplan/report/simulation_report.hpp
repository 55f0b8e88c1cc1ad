#pragma once
// JSON documents of `cedplan simulate` and `cedplan run` (SPEC §11).
#include <string>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/design.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/report/run_detail.hpp"
#include "cedplan/simulation/simulation_result.hpp"
#include "cedplan/simulation/main_job.hpp"
#include "cedplan/simulation/verification.hpp"

namespace cedplan {

// One run: `control_label` is "ced" or "droop". With `series`, the stored samples are included.
[[nodiscard]] nlohmann::ordered_json simulationReport(const Network& network, const ControlConfiguration& control,
                                                      const Scenario& scenario, const SimulationResult& result,
                                                      const std::string& control_label, bool series);

// The main job's report: verdict, design, configuration with the epsilon chosen and why,
// duties and ratings, and every scenario under CED and plain droop. `detail` Full: every
// scenario's runs in full (simulationReport; the document has no `detail` field). Summary: the
// document says `"detail": "summary"`, every scenario its `verdict` and `detail`, and only the
// scenarios of fullDetailReasons (report/run_detail.hpp) are in full, with `full_because`; the
// others' runs are summaries (the run without lines, buses, series and phase-slip groups, with
// `worst_line` and `violated_lines`). `series`: the full runs keep their time series.
[[nodiscard]] nlohmann::ordered_json runReport(const Network& network, const DesignOptions& design_options,
                                               const MainJob& job, bool series,
                                               ReportDetail detail = ReportDetail::Full);

// A few lines for people: the design, what the verification showed, and the verdict.
// `run --csv`: the line loading table (Verification::line_loading) as RFC 4180 CSV with a header
// row: line,ced_max_loading,ced_scenario,droop_max_loading,droop_scenario (shortest round-trip
// numbers; an empty scenario field where no run of that control succeeded).
[[nodiscard]] std::string lineLoadingCsv(const Network& network, const Verification& verification);

[[nodiscard]] std::string runSummaryText(const Network& network, const MainJob& job);

}  // namespace cedplan
