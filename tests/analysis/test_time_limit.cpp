// A whole command's --time-limit (issue 15): a Progress deadline is looked at inside one key
// set's 2L LPs, inside the stress LPs and inside a simulation, and each stops with a typed
// "stopped" result that claims nothing; design and run share the limit (the search gets half).
#include <catch2/catch.hpp>

#include <chrono>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/range_points.hpp"
#include "cedplan/model/network_generator.hpp"
#include "cedplan/simulation/main_job.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;

namespace {

Progress expired() { return Progress{}.withDeadline(Progress::Clock::now() - std::chrono::seconds(1)); }
Progress farAway() { return Progress{}.withTimeLimit(3600.0); }

KeyLineSet keyOf(const Network& net, const char* id) {
  KeyLineSet key(net.numLines());
  key.insert(*net.findLine(id));
  return key;
}

// Counts the LPs' progress through how often stopRequested is asked; stops after `limit` asks.
class StopAfterAsks final : public ProgressObserver {
 public:
  explicit StopAfterAsks(int limit) : limit_(limit) {}
  void advance(ProgressStage, std::uint64_t, std::uint64_t) override {}
  [[nodiscard]] bool stopRequested() const override { return ++asked_ > limit_; }
  [[nodiscard]] int asked() const { return asked_; }

 private:
  int limit_;
  mutable int asked_ = 0;
};

}  // namespace

TEST_CASE("Progress: a deadline stops like a request and is told apart from an interrupt", "[progress][time-limit]") {
  CHECK_FALSE(Progress{}.stopRequested());
  CHECK(Progress{}.stopCause() == StopCause::None);
  CHECK(expired().stopRequested());
  CHECK(expired().deadlinePassed());
  CHECK_FALSE(expired().interruptRequested());
  CHECK(expired().stopCause() == StopCause::TimeLimit);
  CHECK_FALSE(farAway().stopRequested());
  // withDeadline keeps the earlier of two deadlines.
  CHECK(expired().withTimeLimit(3600.0).stopRequested());
  CHECK(farAway().withDeadline(Progress::Clock::now() - std::chrono::seconds(1)).stopRequested());
  StopAfterAsks observer(0);
  const Progress interrupted = Progress(observer).withTimeLimit(3600.0);
  CHECK(interrupted.stopCause() == StopCause::Interrupted);
}

TEST_CASE("lp bounds stop between lines at the deadline with nothing claimed, and are unchanged before it",
          "[lp][time-limit]") {
  const Network net = cedplan::testing::sixBusRadial();
  const KeyLineSet key = keyOf(net, "3-4");
  const FlowBounds whole = boundLineFlows(net, key, BoundMethod::Lp);
  REQUIRE(whole.status == BoundsStatus::Ok);
  REQUIRE(whole.satisficing);

  FlowBoundEvaluator stopped(net, BoundMethod::Lp, expired());
  const FlowBounds none = stopped.bounds(key);
  CHECK(none.status == BoundsStatus::Stopped);
  CHECK_FALSE(none.satisficing);
  CHECK(none.lines.empty());
  CHECK(none.message == "0 of 5 lines bounded");
  CHECK(std::string(toString(BoundsStatus::Stopped)) == "stopped");
  // The Theorem 5.1 test alone never stops half-way (a false "no" would be a wrong proof).
  CHECK(stopped.isSatisficing(key));

  // A stop after three lines: the bounds of the first lines are not returned as if complete.
  StopAfterAsks after_three(3);
  FlowBoundEvaluator partial(net, BoundMethod::Lp, Progress(after_three));
  const FlowBounds cut = partial.bounds(key);
  CHECK(cut.status == BoundsStatus::Stopped);
  CHECK(cut.message == "3 of 5 lines bounded");

  FlowBoundEvaluator in_time(net, BoundMethod::Lp, farAway());
  const FlowBounds same = in_time.bounds(key);
  REQUIRE(same.status == BoundsStatus::Ok);
  for (std::size_t l = 0; l < whole.lines.size(); ++l) {
    CHECK(same.lines[l].ub == whole.lines[l].ub);
    CHECK(same.lines[l].lb == whole.lines[l].lb);
  }
}

TEST_CASE("the stress LPs stop at the deadline with the points so far", "[range][time-limit]") {
  const Network net = cedplan::testing::sixBusRadial();
  const StressPoints whole = lineStressPoints(net);
  CHECK_FALSE(whole.stopped);
  CHECK(whole.points.size() == 10);  // two per line
  const StressPoints none = lineStressPoints(net, expired());
  CHECK(none.stopped);
  CHECK(none.points.empty());
  StopAfterAsks after_two(2);
  const StressPoints two_lines = lineStressPoints(net, Progress(after_two));
  CHECK(two_lines.stopped);
  REQUIRE(two_lines.points.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) CHECK(two_lines.points[i].name == whole.points[i].name);
}

TEST_CASE("a simulation stops at the deadline with status stopped", "[simulation][time-limit]") {
  const Network net = cedplan::testing::sixBusRadial();
  REQUIRE_FALSE(net.scenarios().empty());
  SimulationOptions options;
  const SimulationResult whole = simulate(net, {}, net.scenarios().front(), options);
  REQUIRE(whole.status == SimulationStatus::Ok);
  options.progress = expired();
  const SimulationResult stopped = simulate(net, {}, net.scenarios().front(), options);
  CHECK(stopped.status == SimulationStatus::Stopped);
  CHECK(stopped.message.find("stopped at t = 0") == 0);
  CHECK_FALSE(stopped.synchronized);
}

TEST_CASE("design: the time limit bounds the whole design, the search gets half of it", "[design][time-limit]") {
  const Network net = cedplan::testing::sixBusRadial();
  DesignOptions options;
  options.search.time_limit = 8.0;
  const DesignOptions whole = withWholeTimeLimit(options);
  REQUIRE(whole.search.time_limit);
  CHECK(*whole.search.time_limit == Approx(4.0).epsilon(1e-15));
  REQUIRE(whole.search.progress.deadline());
  const double left =
      std::chrono::duration<double>(*whole.search.progress.deadline() - Progress::Clock::now()).count();
  CHECK(left > 7.0);
  CHECK(left <= 8.0);
  // Without a limit nothing changes (the search keeps its default_time_limit).
  const DesignOptions unlimited = withWholeTimeLimit(DesignOptions{});
  CHECK_FALSE(unlimited.search.time_limit);
  CHECK_FALSE(unlimited.search.progress.deadline());

  // A deadline already passed: the key set's bounds are stopped, so no design is claimed valid.
  DesignOptions late;
  late.key = keyOf(net, "3-4");
  late.search.progress = expired();
  const Design design = designConfiguration(net, late);
  CHECK_FALSE(design.valid);
  CHECK(design.bounds.status == BoundsStatus::Stopped);
  const DesignCheck* failed = design.firstFailedCheck();
  REQUIRE(failed != nullptr);
  CHECK(failed->id == DesignCheckId::Theorem51);
}

TEST_CASE("run: a time limit that runs out ends the job as stopped by the time limit, not judged",
          "[main-job][time-limit]") {
  const Network net = cedplan::testing::sixBusRadial();
  MainJobOptions options;
  options.design.search.time_limit = 1e-6;  // over before the first scenario
  const MainJob job = runMainJob(net, options);
  CHECK(job.interrupted);
  CHECK(job.stopped_by == StopCause::TimeLimit);
  CHECK(job.verdict == Verdict::Interrupted);
  CHECK(job.verification.scenarios.empty());
  REQUIRE_FALSE(job.reasons.empty());
  CHECK(job.reasons.front().kind == VerdictReasonKind::Interrupted);
}
