#pragma once
// How much of each verified scenario the run report keeps (issue 13 item 4, docs/verification.md
// "Report detail"): every scenario's summary, and the per-line and per-bus results only of the
// scenarios that decide the verdict, unless `--detail full` asks for all of them.
#include <array>
#include <cstddef>
#include <vector>

#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/simulation/main_job.hpp"

namespace cedplan {

enum class ReportDetail {
  Summary,  // per scenario: its verdict, worst line, violated lines, CED duties; full only where it decides
  Full,     // every scenario with every line and bus (the report as it was before issue 13)
};
template <>
struct EnumNames<ReportDetail> {
  static constexpr std::array<EnumName<ReportDetail>, 2> entries{{{ReportDetail::Summary, "summary"}, {ReportDetail::Full, "full"}}};
};

// Why a summary report keeps a scenario in full (its `full_because`), in this order.
enum class FullDetailReason {
  File,               // one of the network file's own scenarios (the first kFullFileScenarios)
  CedFailure,         // a verdict reason names it (failed under CED; the kFullCedFailures most loaded)
  WorstCedLoading,    // attains the verdict's worst line loading under CED
  CedOutsideRating,   // the most loaded scenario whose simulated CED P_G leaves a rating
  WorstDroopLoading,  // attains the worst line loading under plain droop
  DroopLoss,          // plain droop lost synchronization (the first kFullDroopLosses)
};
template <>
struct EnumNames<FullDetailReason> {
  static constexpr std::array<EnumName<FullDetailReason>, 6> entries{{{FullDetailReason::File, "file"}, {FullDetailReason::CedFailure, "ced_failure"}, {FullDetailReason::WorstCedLoading, "worst_ced_loading"}, {FullDetailReason::CedOutsideRating, "ced_outside_rating"}, {FullDetailReason::WorstDroopLoading, "worst_droop_loading"}, {FullDetailReason::DroopLoss, "droop_loss"}}};
};

// Bounds on the scenarios kept in full, so that the report's size does not grow with the
// number of failures: the other failures keep their summary (status, violated lines).
inline constexpr std::size_t kFullFileScenarios = 10;
inline constexpr std::size_t kFullCedFailures = 10;
inline constexpr std::size_t kFullDroopLosses = 2;

// Per scenario of job.verification.scenarios, why a summary report keeps it in full (empty: its
// summary only). The categories are those the HTML report plots (html_scenario_plots.hpp).
[[nodiscard]] std::vector<std::vector<FullDetailReason>> fullDetailReasons(const Network& network, const MainJob& job);

}  // namespace cedplan
