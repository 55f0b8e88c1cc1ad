// The key line searches report progress and stop on request (SearchOptions::progress): the
// result is then marked interrupted and incomplete, like one cut by the time limit.
#include <catch2/catch.hpp>

#include <mutex>
#include <vector>

#include "cedplan/report/outcome_text.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/model/network_generator.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;

namespace {

// Records every report; asks to stop once `stop_after` units are reported done.
class Recorder final : public ProgressObserver {
 public:
  explicit Recorder(std::uint64_t stop_after = UINT64_MAX) : stop_after_(stop_after) {}
  void advance(ProgressStage stage, std::uint64_t done, std::uint64_t total) override {
    const std::lock_guard lock(mutex_);
    reports.push_back({stage, done, total});
    most_ = std::max(most_, done);
  }
  [[nodiscard]] bool stopRequested() const override {
    const std::lock_guard lock(mutex_);
    return most_ >= stop_after_;
  }
  struct Report {
    ProgressStage stage;
    std::uint64_t done, total;
  };
  std::vector<Report> reports;

 private:
  mutable std::mutex mutex_;
  std::uint64_t stop_after_;
  std::uint64_t most_ = 0;
};

Network radial(std::size_t buses) {
  NetworkGeneratorOptions options;
  options.buses = buses;
  return generateNetwork(options, 1);
}

}  // namespace

TEST_CASE("search --mode all reports k of 2^L sets and, watched or not, finds the same sets", "[search][progress]") {
  const Network net = radial(11);  // 10 lines: at most 1024 sets
  SearchOptions options;
  options.bounds.method = BoundMethod::Tightened;
  const SearchResult plain = searchKeyLineSets(net, options);
  Recorder recorder;
  options.progress = Progress(recorder);
  const SearchResult watched = searchKeyLineSets(net, options);
  CHECK(watched.complete());
  CHECK_FALSE(watched.interrupted());
  CHECK(watched.satisficing() == plain.satisficing());
  CHECK(watched.irreducible() == plain.irreducible());
  REQUIRE(!recorder.reports.empty());
  std::uint64_t previous = 0;
  for (const auto& r : recorder.reports) {
    CHECK(r.stage == ProgressStage::Search);
    CHECK(r.total == 1024);
    CHECK(r.done % 16 == 0);  // once per clock stride of 16 tests
    CHECK(r.done >= previous);
    CHECK(r.done <= plain.tested());
    previous = r.done;
  }
}

TEST_CASE("a stop request ends search --mode all at the next stride, marked interrupted", "[search][progress]") {
  const Network net = radial(21);  // 2^20 sets, > 200000 satisficing: seconds without a stop
  SearchOptions options;
  options.bounds.method = BoundMethod::Tightened;
  options.force = true;
  Recorder recorder(64);
  options.progress = Progress(recorder);
  const SearchResult result = searchKeyLineSets(net, options);
  CHECK(result.interrupted());
  CHECK_FALSE(result.complete());
  CHECK(result.tested() == 64);  // the request is seen where it is made: at 64 tests, not one more
  CHECK(result.summary.stopped_by == SearchStop::Interrupted);
  CHECK_THAT(searchNote(options, result), Catch::Contains("stopped by an interrupt after 64 tests"));
}

TEST_CASE("a stop request ends the scalable searches unproven, marked interrupted", "[search][progress]") {
  const Network net = radial(60);
  for (const SearchMode mode : {SearchMode::Minimal, SearchMode::Irreducible}) {
    INFO(toString(mode));
    SearchOptions options;
    options.mode = mode;
    options.bounds.method = BoundMethod::Tightened;
    options.time_limit = 10.0;
    Recorder stop_now(0);  // stops before the first test of a descent
    options.progress = Progress(stop_now);
    const SearchResult result = searchKeyLineSets(net, options);
    CHECK(result.interrupted());
    CHECK_FALSE(result.complete());
    CHECK_FALSE(result.proven());
    CHECK(result.summary.stopped_by == SearchStop::Interrupted);
    // Unwatched, the same search ends with a result, not interrupted.
    options.progress = Progress{};
    const SearchResult free = searchKeyLineSets(net, options);
    CHECK_FALSE(free.interrupted());
    CHECK(free.tested() > result.tested());
  }
}

TEST_CASE("a stop request ends the forced-lines batch within a few tests, not after L of them", "[search][progress]") {
  // Issue 15 item 5: the scalable searches start with one batch of L tests (E minus each line),
  // which used to run to its end whatever the time limit or Ctrl-C said. 299 lines, one thread:
  // asked to stop after the first reported tests, the search tests far fewer than L sets.
  const Network net = radial(300);
  for (const SearchMode mode : {SearchMode::Minimal, SearchMode::Irreducible}) {
    INFO(toString(mode));
    Recorder recorder(1);  // stop as soon as any progress is reported
    SearchOptions options;
    options.mode = mode;
    options.bounds.method = BoundMethod::Tightened;
    options.threads = 1;
    options.progress = Progress(recorder);
    const SearchResult result = searchKeyLineSets(net, options);
    CHECK(result.summary.stopped_by == SearchStop::Interrupted);
    CHECK(result.tested() < 100);  // the progress stride is 32 tests; L = 299
    // What the cut batch claims is still true: every line it calls forced is in every satisficing set.
    for (const LineIndex l : result.sizeBounds()->forced) {
      KeyLineSet without = KeyLineSet::all(net.numLines());
      without.erase(l);
      CHECK_FALSE(isConstraintSatisficing(net, without, BoundMethod::Tightened));
    }
  }
}
