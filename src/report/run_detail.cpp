#include "cedplan/report/run_detail.hpp"

#include <algorithm>
#include <numeric>
#include <optional>

namespace cedplan {

namespace {

// max |P|/pmax of a scenario's CED run over its lines (0 for a run without line results).
double cedLoading(const Network& network, const ScenarioVerification& sv) {
  double worst = 0.0;
  for (std::size_t l = 0; l < sv.ced.lines.size() && l < network.numLines(); ++l)
    worst = std::max(worst, sv.ced.lines[l].max_abs_flow / network.line(LineIndex{l}).pmax);
  return worst;
}

// The scenario attaining the largest loading of a line_loading column.
std::optional<std::size_t> worstScenario(const Verification& v, double LineLoading::*loading,
                                         std::optional<std::size_t> LineLoading::*at) {
  std::optional<std::size_t> scenario;
  double worst = 0.0;
  for (const LineLoading& row : v.line_loading) {
    if (!(row.*at) || *(row.*at) >= v.scenarios.size()) continue;
    if (!scenario || row.*loading > worst) {
      worst = row.*loading;
      scenario = row.*at;
    }
  }
  return scenario;
}

}  // namespace

std::vector<std::vector<FullDetailReason>> fullDetailReasons(const Network& network, const MainJob& job) {
  const Verification& v = job.verification;
  const std::size_t n = v.scenarios.size();
  std::vector<std::vector<FullDetailReason>> reasons(n);
  const auto add = [&](std::size_t i, FullDetailReason why) {
    if (i < n && std::find(reasons[i].begin(), reasons[i].end(), why) == reasons[i].end()) reasons[i].push_back(why);
  };
  // Scenario indices by CED loading, largest first (ties: report order), as the HTML ranks them.
  std::vector<double> loading(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) loading[i] = cedLoading(network, v.scenarios[i]);
  std::vector<std::size_t> by_loading(n);
  std::iota(by_loading.begin(), by_loading.end(), 0);
  std::stable_sort(by_loading.begin(), by_loading.end(),
                   [&](std::size_t a, std::size_t b) { return loading[a] > loading[b]; });

  std::size_t file = 0;
  for (std::size_t i = 0; i < n && file < kFullFileScenarios; ++i)
    if (v.scenarios[i].origin == ScenarioOrigin::File) {
      add(i, FullDetailReason::File);
      ++file;
    }
  std::vector<char> failed(n, 0);
  for (const VerdictReason& r : job.reasons)
    if (r.kind == VerdictReasonKind::CedRunFailed || r.kind == VerdictReasonKind::CedNotSynchronized ||
        r.kind == VerdictReasonKind::CedInconclusive || r.kind == VerdictReasonKind::CedLineExceeded)
      if (r.scenario < n) failed[r.scenario] = 1;
  std::size_t failures = 0;
  for (const std::size_t i : by_loading)
    if (failed[i] && failures < kFullCedFailures) {
      add(i, FullDetailReason::CedFailure);
      ++failures;
    }
  if (const auto i = worstScenario(v, &LineLoading::ced_max_loading, &LineLoading::ced_scenario))
    add(*i, FullDetailReason::WorstCedLoading);
  for (const std::size_t i : by_loading)
    if (!v.scenarios[i].outsideRange() && !v.scenarios[i].under_rated.empty()) {
      add(i, FullDetailReason::CedOutsideRating);
      break;
    }
  if (const auto i = worstScenario(v, &LineLoading::droop_max_loading, &LineLoading::droop_scenario))
    add(*i, FullDetailReason::WorstDroopLoading);
  std::size_t losses = 0;
  for (std::size_t i = 0; i < n && losses < kFullDroopLosses; ++i)
    if (!v.scenarios[i].droop.synchronized) {
      add(i, FullDetailReason::DroopLoss);
      ++losses;
    }
  return reasons;
}

}  // namespace cedplan
