// The main job on the examples: the figures the "done when" names.
#include <catch2/catch.hpp>
#include <cmath>

#include "cedplan/report/outcome_text.hpp"
#include "cedplan/simulation/main_job.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using cedplan::testing::busId;
using cedplan::testing::lineId;

namespace {
const ScenarioVerification& scenarioNamed(const Verification& v, const std::string& name) {
  for (const ScenarioVerification& s : v.scenarios)
    if (s.scenario.name == name) return s;
  FAIL("no scenario " << name);
  return v.scenarios.front();
}
}  // namespace

TEST_CASE("grid-tied: droop slips after the largest load step; CED holds the tie line at its limit at dw = 0",
          "[main-job]") {
  const Network net = cedplan::testing::gridTied3();
  MainJobOptions options;
  options.verification.samples = 20;
  const MainJob job = runMainJob(net, options);
  REQUIRE(job.design.valid);
  const ScenarioVerification& t = scenarioNamed(job.verification, "table-6.6");
  // Plain droop: Theorem 3.1 excludes an equilibrium after t = 25 (cut {4}: 5 > 4) and it slips there.
  CHECK(t.prediction.equilibrium_excluded);
  CHECK(t.prediction.at == 25.0);
  CHECK_FALSE(t.droop.synchronized);
  CHECK(t.droop.slip.detected);
  CHECK(t.droop.slip.first_time > 25.0);
  CHECK(t.droop.slip.lines == std::vector<LineIndex>{lineId(net, "2-4")});
  // CED: synchronized to the grid, tie line within 0.1 % of pmax = 3.5 and close to it.
  CHECK(t.ced.synchronized);
  for (const BusResult& b : t.ced.buses) CHECK(std::abs(b.final_delta_omega) < 1e-6);
  const double tie = t.ced.lines[lineId(net, "2-4").value()].max_abs_flow;
  CHECK(tie <= 3.5 * 1.001);
  CHECK(tie >= 3.4);
  // Every scenario held; the CED inverter needs at most epsilon*pmax beyond pg_max = 2
  // (the |P| -> pmax limit of its duty, see test_ced_rating).
  CHECK(job.verification.ced_failures == 0);
  CHECK(job.verdict == Verdict::NeedsLargerCedRating);
  REQUIRE(job.rating.choices.size() == 1);
  const CedRatingChoice& c = job.rating.choices.front();
  CHECK(c.bus == busId(net, "2"));
  CHECK(c.rating_max > 2.0);
  CHECK(c.rating_max <= 2.0 + c.epsilon * 3.5 + 1e-6);
  CHECK(job.rating.control.ced.front().epsilon == c.epsilon);
}

TEST_CASE("star: no key line, plain droop is safe everywhere, so the verdict is valid", "[main-job]") {
  MainJobOptions options;
  options.verification.samples = 20;
  const MainJob job = runMainJob(cedplan::testing::star6(), options);
  CHECK(job.verdict == Verdict::Valid);
  CHECK(job.reasons.empty());
  CHECK(job.verification.droop_losses == 0);
}

TEST_CASE("meshed: no deployable key set, so the verdict is invalid with the design's reason", "[main-job]") {
  MainJobOptions options;
  options.verification.samples = 2;
  const Network net = cedplan::testing::sixBusMeshed();
  const MainJob job = runMainJob(net, options);
  CHECK(job.verdict == Verdict::Invalid);
  REQUIRE_FALSE(job.reasons.empty());
  CHECK(job.reasons.front().kind == VerdictReasonKind::DesignInvalid);
  CHECK_THAT(verdictReasons(net, job).front(), Catch::Contains("Definition 6.6"));
}

TEST_CASE("a fixed epsilon is used as given", "[main-job]") {
  MainJobOptions options;
  options.verification.samples = 5;
  options.epsilon = 0.2;
  const MainJob job = runMainJob(cedplan::testing::gridTied3(), options);
  REQUIRE(job.rating.control.ced.size() == 1);
  CHECK(job.rating.control.ced.front().epsilon == 0.2);
}
