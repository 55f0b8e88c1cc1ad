#include "cedplan/analysis/key_line_search.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <unordered_map>

#include "analysis/search_modes.hpp"
#include "cedplan/analysis/flow_bounds.hpp"

namespace cedplan {

namespace {
// Read the clock once per this many Theorem 5.1 tests (a test costs microseconds).
constexpr std::uint64_t kClockStride = 16;

// Size first, then lexicographic by line indices: among equal sizes the set holding the
// smallest line of the symmetric difference comes first.
bool bySizeThenLines(const KeyLineSet& a, const KeyLineSet& b) {
  const std::size_t size_a = a.size();
  const std::size_t size_b = b.size();
  if (size_a != size_b) return size_a < size_b;
  const auto& wa = a.words();
  const auto& wb = b.words();
  for (std::size_t i = 0; i < std::min(wa.size(), wb.size()); ++i) {
    const std::uint64_t diff = wa[i] ^ wb[i];
    if (diff != 0) return (wa[i] & (diff & (~diff + 1))) != 0;
  }
  return false;
}

// The time limit and the caller's stop request, looked at once per kClockStride tests (when
// progress is also reported: at most 2^L sets are tested, 0 = more than 2^63); the work budget
// (one unit per test; the search is sequential, so the count is deterministic) at every test.
class Deadline {
 public:
  Deadline(std::optional<double> limit_s, std::optional<std::uint64_t> work_limit, const Progress& progress,
           std::size_t num_lines)
      : limit_(limit_s),
        work_limit_(work_limit),
        progress_(progress),
        total_(num_lines < 64 ? std::uint64_t{1} << num_lines : 0),
        start_(std::chrono::steady_clock::now()) {}
  [[nodiscard]] bool passed(std::uint64_t tests_so_far) {
    if (work_limit_ && tests_so_far >= *work_limit_) {
      budget_spent_ = true;
      return true;
    }
    if (tests_so_far % kClockStride != 0) return false;
    progress_.advance(ProgressStage::Search, tests_so_far, total_);
    if (progress_.stopRequested()) {
      interrupted_ = true;
      return true;
    }
    if (!limit_) return false;
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
    return elapsed.count() > *limit_;
  }
  [[nodiscard]] bool interrupted() const { return interrupted_; }
  [[nodiscard]] const char* stopReason() const {
    if (interrupted_) return "an interrupt";
    return budget_spent_ ? "the work budget" : "the time limit";
  }

 private:
  std::optional<double> limit_;
  std::optional<std::uint64_t> work_limit_;
  bool budget_spent_ = false;
  Progress progress_;
  std::uint64_t total_;
  std::chrono::steady_clock::time_point start_;
  bool interrupted_ = false;
};

std::string searchNote(BoundMethod method) {
  if (method == BoundMethod::Faithful)
    return "the faithful Theorem 5.1 test is not monotone: subsets of a non-satisficing set were "
           "not explored (Lemma 5.2.B pruning), so satisficing sets below a failing set may be "
           "missing";
  return std::string("the ") + toString(method) +
         " Theorem 5.1 test is monotone (a key line only adds a constraint), so the Lemma 5.2.B pruning loses no "
         "satisficing set: every satisficing set is listed";
}
}  // namespace

const char* toString(SearchMode mode) {
  switch (mode) {
    case SearchMode::All: return "all";
    case SearchMode::Irreducible: return "irreducible";
    case SearchMode::Minimal: return "minimal";
  }
  return "?";
}

std::optional<SearchMode> parseSearchMode(std::string_view text) {
  if (text == "all") return SearchMode::All;
  if (text == "irreducible") return SearchMode::Irreducible;
  if (text == "minimal") return SearchMode::Minimal;
  return std::nullopt;
}

std::optional<std::string> searchRefusal(const Network& network, const SearchOptions& options) {
  if (options.mode != SearchMode::All || options.force) return std::nullopt;
  if (network.numLines() <= options.max_lines_for_all) return std::nullopt;
  return "search --mode all enumerates up to 2^L key line sets and this network has L = " +
         std::to_string(network.numLines()) + " lines (limit " + std::to_string(options.max_lines_for_all) +
         "); use the scalable modes --mode minimal|irreducible, or --force "
         "(with --time-limit) to run it anyway";
}

namespace {
// Procedure 5.2 / Lemma 5.2: breadth-first from E, one set size per level; each satisficing
// set is expanded once into its one-smaller subsets, each set is tested at most once.
SearchResult searchAll(const Network& network, const SearchOptions& options) {
  SearchResult result;
  BoundsWorkspace workspace;
  Deadline deadline(options.time_limit_s, options.work_limit, options.progress, network.numLines());
  std::unordered_map<KeyLineSet, bool> verdicts;
  bool stopped = false;
  const auto test = [&](const KeyLineSet& set) -> std::optional<bool> {
    if (deadline.passed(result.tested)) {
      stopped = true;
      return std::nullopt;
    }
    ++result.tested;
    const bool ok = isConstraintSatisficing(network, set, BoundOptions{options.method, options.capacity_rows}, workspace);
    verdicts.emplace(set, ok);
    if (ok) result.satisficing.push_back(set);
    return ok;
  };

  std::vector<KeyLineSet> level;
  std::vector<KeyLineSet> next_level;
  const KeyLineSet everything = KeyLineSet::all(network.numLines());
  if (const auto ok = test(everything); ok && *ok) level.push_back(everything);
  while (!level.empty() && !stopped) {
    for (const KeyLineSet& set : level) {
      bool satisficing_subset = false;
      for (const LineIndex l : set.lines()) {
        KeyLineSet subset = set;
        subset.erase(l);
        std::optional<bool> ok;
        if (const auto it = verdicts.find(subset); it != verdicts.end()) {
          ok = it->second;
        } else {
          ok = test(subset);
          if (ok && *ok) next_level.push_back(std::move(subset));
        }
        if (!ok) break;
        satisficing_subset = satisficing_subset || *ok;
      }
      if (stopped) break;
      if (!satisficing_subset) result.irreducible.push_back(set);
    }
    level.swap(next_level);
    next_level.clear();
  }

  result.complete = !stopped;
  std::sort(result.satisficing.begin(), result.satisficing.end(), bySizeThenLines);
  std::sort(result.irreducible.begin(), result.irreducible.end(), bySizeThenLines);
  if (!result.irreducible.empty()) {
    result.minimum_size = result.irreducible.front().size();
    for (const KeyLineSet& set : result.irreducible)
      if (set.size() == *result.minimum_size) result.minimal.push_back(set);
  }
  result.note = searchNote(options.method);
  result.interrupted = deadline.interrupted();
  if (stopped)
    result.note += std::string("; stopped by ") + deadline.stopReason() + " after " + std::to_string(result.tested) +
                   " tests: the lists are partial, and only sets whose one-smaller subsets were "
                   "all tested are classified irreducible";
  return result;
}
}  // namespace

SearchResult searchKeyLineSets(const Network& network, const SearchOptions& options) {
  switch (options.mode) {
    case SearchMode::Irreducible: return search::searchIrreducible(network, options);
    case SearchMode::Minimal: return search::searchMinimal(network, options);
    case SearchMode::All: break;
  }
  return searchAll(network, options);
}

}  // namespace cedplan
