// run's verification reports scenario k of n and stops between scenarios on request
// (VerificationOptions::progress, MainJobOptions::progress).
#include <catch2/catch.hpp>

#include <vector>

#include "cedplan/report/outcome_text.hpp"
#include "cedplan/analysis/design.hpp"
#include "cedplan/simulation/main_job.hpp"
#include "cedplan/simulation/verification.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;

namespace {

// Records every report (single-threaded here); asks to stop once `stop_after` scenarios are done.
class Recorder final : public ProgressObserver {
 public:
  explicit Recorder(std::uint64_t stop_after) : stop_after_(stop_after) {}
  void advance(ProgressStage stage, std::uint64_t done, std::uint64_t total) override {
    reports.push_back({stage, done, total});
    if (stage == ProgressStage::Verification) verified_ = done;
  }
  [[nodiscard]] bool stopRequested() const override { return verified_ >= stop_after_; }
  struct Report {
    ProgressStage stage;
    std::uint64_t done, total;
  };
  std::vector<Report> reports;

 private:
  std::uint64_t stop_after_;
  std::uint64_t verified_ = 0;
};

}  // namespace

TEST_CASE("verification reports k of n scenarios and stops after the current one on request", "[verification][progress]") {
  const Network net = cedplan::testing::sixBusRadial();
  const Design design = designConfiguration(net, DesignOptions{});
  REQUIRE(design.valid);
  VerificationOptions options;
  options.samples = 5;
  const std::uint64_t planned = 1 + 2 * 5 + 5;  // the file's scenario, 2 stress points per line, samples
  Recorder recorder(3);
  options.progress = Progress(recorder);
  const Verification v = verifyConfiguration(net, controlFromDesign(design), options);
  CHECK(v.interrupted);
  CHECK(v.planned == planned);
  CHECK(v.scenarios.size() == 3);
  REQUIRE(recorder.reports.size() == 4);  // 0, 1, 2, 3 of 16
  for (std::size_t k = 0; k < recorder.reports.size(); ++k) {
    CHECK(recorder.reports[k].stage == ProgressStage::Verification);
    CHECK(recorder.reports[k].done == k);
    CHECK(recorder.reports[k].total == planned);
  }
  // The scenarios kept are the first three of an uninterrupted verification, unchanged.
  options.progress = Progress{};
  const Verification whole = verifyConfiguration(net, controlFromDesign(design), options);
  CHECK_FALSE(whole.interrupted);
  REQUIRE(whole.scenarios.size() == planned);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(v.scenarios[k].scenario.name == whole.scenarios[k].scenario.name);
    CHECK(v.scenarios[k].ced.synchronized == whole.scenarios[k].ced.synchronized);
  }
}

TEST_CASE("the main job stopped during verification is interrupted, not judged", "[main-job][progress]") {
  const Network net = cedplan::testing::sixBusRadial();
  MainJobOptions options;
  options.verification.samples = 5;
  Recorder recorder(2);
  options.progress = Progress(recorder);
  const MainJob job = runMainJob(net, options);
  CHECK(job.interrupted);
  CHECK(job.verdict == Verdict::Interrupted);
  CHECK(std::string(toString(job.verdict)) == "interrupted");
  CHECK(job.verification.scenarios.size() == 2);
  REQUIRE_FALSE(job.reasons.empty());
  CHECK(job.reasons.front().kind == VerdictReasonKind::Interrupted);
  CHECK(verdictReasons(net, job).front() == "interrupted after 2 of 20 scenarios: the verdict is not known");  // 16 + 4 duty corners
  // The design's comparison of alternatives reported its duty bounds (stage Rating) before the
  // verification began.
  bool rating_seen = false;
  for (const auto& r : recorder.reports) rating_seen = rating_seen || r.stage == ProgressStage::Rating;
  CHECK(rating_seen);
}
