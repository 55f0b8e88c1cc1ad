// Which scenarios a summary run report keeps in full (report/run_detail.hpp, issue 13 item 4).
#include <catch2/catch.hpp>

#include <algorithm>

#include "cedplan/report/run_detail.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;

namespace {

// A scenario whose runs loaded every line of `network` to `ced_loading` (CED) and `droop_loading`
// (plain droop) times its pmax; synchronized under both unless said otherwise.
ScenarioVerification scenario(const Network& network, const std::string& name, ScenarioOrigin origin,
                              double ced_loading, double droop_loading, bool droop_synchronized = true) {
  ScenarioVerification sv;
  sv.scenario.name = name;
  sv.origin = origin;
  for (const Line& line : network.lines()) {
    sv.ced.lines.push_back(LineResult{ced_loading * line.pmax, 1.0, 0.0, 0.0, false, 0.0});
    sv.droop.lines.push_back(LineResult{droop_loading * line.pmax, 1.0, 0.0, 0.0, false, 0.0});
  }
  sv.ced.synchronized = true;
  sv.droop.synchronized = droop_synchronized;
  return sv;
}

bool has(const std::vector<FullDetailReason>& reasons, FullDetailReason r) {
  return std::find(reasons.begin(), reasons.end(), r) != reasons.end();
}

// line_loading as the verification makes it: per line the largest loading and its scenario.
void fillLineLoading(const Network& network, Verification& v) {
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    LineLoading row;
    row.line = LineIndex{l};
    for (std::size_t i = 0; i < v.scenarios.size(); ++i) {
      const double pmax = network.line(LineIndex{l}).pmax;
      const std::vector<LineResult>& ced_lines = v.scenarios[i].ced.lines;  // empty: CED not run
      const double ced = ced_lines.empty() ? 0.0 : ced_lines[l].max_abs_flow / pmax;
      const double droop = v.scenarios[i].droop.lines[l].max_abs_flow / pmax;
      if (!row.ced_scenario || ced > row.ced_max_loading) {
        row.ced_max_loading = ced;
        row.ced_scenario = i;
      }
      if (!row.droop_scenario || droop > row.droop_max_loading) {
        row.droop_max_loading = droop;
        row.droop_scenario = i;
      }
    }
    v.line_loading.push_back(row);
  }
}

}  // namespace

TEST_CASE("run detail: the deciding scenarios are kept in full, at most kFullCedFailures failures, the most loaded",
          "[report][detail]") {
  const Network net = cedplan::testing::sixBusRadial();
  MainJob job;
  Verification& v = job.verification;
  v.scenarios.push_back(scenario(net, "file", ScenarioOrigin::File, 0.5, 0.6));
  // 12 failures (a line beyond pmax under CED), loadings 1.01 .. 1.12 in a shuffled order.
  const std::vector<int> order{7, 2, 11, 0, 5, 9, 1, 10, 3, 8, 6, 4};
  for (const int k : order) {
    v.scenarios.push_back(scenario(net, "fail-" + std::to_string(k), ScenarioOrigin::Stress, 1.01 + 0.01 * k, 0.7));
    job.reasons.push_back({VerdictReasonKind::CedLineExceeded, v.scenarios.size() - 1, LineIndex{0}, 0, 0});
  }
  // Held scenarios; plain droop loses synchronization in three, and overloads most in one.
  for (int k = 0; k < 10; ++k)
    v.scenarios.push_back(scenario(net, "held-" + std::to_string(k), ScenarioOrigin::Sample, 0.8, k == 6 ? 1.9 : 0.7,
                                   k != 2 && k != 4 && k != 8));
  v.scenarios[13 + 5].under_rated = {0};  // a held scenario whose CED P_G left its rating
  fillLineLoading(net, v);

  const std::vector<std::vector<FullDetailReason>> why = fullDetailReasons(net, job);
  REQUIRE(why.size() == v.scenarios.size());
  CHECK(why[0] == std::vector<FullDetailReason>{FullDetailReason::File});
  std::size_t failures_kept = 0;
  for (std::size_t i = 1; i <= 12; ++i) {
    const int k = order[i - 1];
    CHECK(has(why[i], FullDetailReason::CedFailure) == (k >= 2));  // the 10 most loaded of the 12
    failures_kept += has(why[i], FullDetailReason::CedFailure) ? 1 : 0;
  }
  CHECK(failures_kept == kFullCedFailures);
  // The worst CED loading is the failure at 1.12 (k = 11, the third failure).
  CHECK(has(why[3], FullDetailReason::WorstCedLoading));
  CHECK(has(why[13 + 5], FullDetailReason::CedOutsideRating));
  CHECK(why[13 + 6] == std::vector<FullDetailReason>{FullDetailReason::WorstDroopLoading});
  // The first two droop losses (held-2, held-4), not the third (held-8).
  CHECK(why[13 + 2] == std::vector<FullDetailReason>{FullDetailReason::DroopLoss});
  CHECK(why[13 + 4] == std::vector<FullDetailReason>{FullDetailReason::DroopLoss});
  CHECK(why[13 + 8].empty());
  std::size_t kept = 0;
  for (const auto& w : why) kept += w.empty() ? 0 : 1;
  CHECK(kept == 1 + kFullCedFailures + 1 + 1 + 2);  // file, failures, rating, worst droop, 2 losses
}

TEST_CASE("run detail: a droop-only audit keeps the worst plain droop scenario and its losses", "[report][detail]") {
  const Network net = cedplan::testing::sixBusRadial();
  MainJob job;
  job.reasons.push_back({VerdictReasonKind::DesignInvalid, 0, LineIndex{0}, 0, 0});
  Verification& v = job.verification;
  v.droop_only = true;
  for (int k = 0; k < 8; ++k) {
    ScenarioVerification sv = scenario(net, "s" + std::to_string(k), ScenarioOrigin::Stress, 0.0, 0.5 + 0.1 * k, k < 5);
    sv.ced_ran = false;
    sv.ced = SimulationResult{};
    v.scenarios.push_back(std::move(sv));
  }
  fillLineLoading(net, v);
  for (LineLoading& row : v.line_loading) row.ced_scenario.reset();  // no CED run
  const std::vector<std::vector<FullDetailReason>> why = fullDetailReasons(net, job);
  CHECK(why[7] == std::vector<FullDetailReason>{FullDetailReason::WorstDroopLoading});
  CHECK(why[5] == std::vector<FullDetailReason>{FullDetailReason::DroopLoss});
  CHECK(why[6] == std::vector<FullDetailReason>{FullDetailReason::DroopLoss});
  for (std::size_t i = 0; i < 5; ++i) CHECK(why[i].empty());
}
