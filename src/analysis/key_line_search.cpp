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

// Memory a line id of a listed set takes in the JSON report (nlohmann node, string, array slot):
// measured ~100 bytes on the 40-line path of tests/cli/test_cli.cpp (1.1 GB for 310,689 sets of
// ~35 lines). The mode all search charges it against SearchOptions::memory_cap_bytes.
constexpr std::size_t kReportBytesPerLine = 100;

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
    if (progress_.interruptRequested()) {
      interrupted_ = true;
      return true;
    }
    if (progress_.deadlinePassed()) return true;  // a whole command's limit: reported as the time limit
    if (!limit_) return false;
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
    return elapsed.count() > *limit_;
  }
  [[nodiscard]] SearchStop stopReason() const {
    if (interrupted_) return SearchStop::Interrupted;
    return budget_spent_ ? SearchStop::WorkBudget : SearchStop::TimeLimit;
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

}  // namespace

bool searchIsHopeless(const Network& network, const SearchOptions& options) {
  return options.mode == SearchMode::All && !options.force && network.numLines() > options.max_lines_for_all;
}

namespace {
// Procedure 5.2 / Lemma 5.2: breadth-first from E, one set size per level; each satisficing
// set is expanded once into its one-smaller subsets, each set is tested at most once.
SearchResult searchAll(const Network& network, const SearchOptions& options) {
  SearchResult result;
  ExhaustiveSearch& found = result.detail.emplace<ExhaustiveSearch>();
  std::uint64_t& tested = result.summary.tested;
  FlowBoundEvaluator evaluator(network, options.bounds);
  Deadline deadline(options.time_limit, options.search_budget, options.progress, network.numLines());
  std::unordered_map<KeyLineSet, bool> verdicts;
  // What one tested set may keep: its verdict entry, a copy in the satisficing list and one in
  // the next level (each a bitset and the container's bookkeeping), and, when satisficing, its
  // line ids in the report (kReportBytesPerLine each). The search stops at the memory cap like at
  // its time limit (issue 15: 40 lines with --force used to run the machine out of memory).
  const std::size_t bytes_per_test =
      3 * (sizeof(KeyLineSet) + sizeof(std::uint64_t) * ((network.numLines() + 63) / 64) + 4 * sizeof(void*));
  std::size_t bytes_kept = 0;
  bool stopped = false;
  bool memory_cap = false;
  const auto test = [&](const KeyLineSet& set) -> std::optional<bool> {
    if (deadline.passed(tested)) {
      stopped = true;
      return std::nullopt;
    }
    const std::size_t if_satisficing = bytes_per_test + set.size() * kReportBytesPerLine;
    if (bytes_kept + if_satisficing > options.memory_cap_bytes) {
      stopped = memory_cap = true;
      return std::nullopt;
    }
    ++tested;
    const bool ok = evaluator.isSatisficing(set);
    verdicts.emplace(set, ok);
    bytes_kept += ok ? if_satisficing : bytes_per_test;
    if (ok) found.satisficing.push_back(set);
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
      if (!satisficing_subset) found.irreducible.push_back(set);
    }
    level.swap(next_level);
    next_level.clear();
  }

  if (stopped) result.summary.stopped_by = memory_cap ? SearchStop::MemoryCap : deadline.stopReason();
  std::sort(found.satisficing.begin(), found.satisficing.end(), bySizeThenLines);
  std::sort(found.irreducible.begin(), found.irreducible.end(), bySizeThenLines);
  return result;
}
}  // namespace

std::vector<KeyLineSet> SearchResult::satisficing() const {
  if (const auto* all = std::get_if<ExhaustiveSearch>(&detail)) return all->satisficing;
  if (const auto* minimal = std::get_if<MinimalSearch>(&detail))
    return minimal->best ? std::vector<KeyLineSet>{*minimal->best} : std::vector<KeyLineSet>{};
  return irreducible();
}

std::vector<KeyLineSet> SearchResult::irreducible() const {
  if (const auto* all = std::get_if<ExhaustiveSearch>(&detail)) return all->irreducible;
  std::vector<KeyLineSet> sets;
  for (const IrreducibilityProof& p : proofs()) sets.push_back(p.set);
  return sets;
}

std::vector<IrreducibilityProof> SearchResult::proofs() const {
  if (const auto* irreducible = std::get_if<IrreducibleSearch>(&detail)) return irreducible->found;
  if (const auto* minimal = std::get_if<MinimalSearch>(&detail))
    return minimal->proof ? std::vector<IrreducibilityProof>{*minimal->proof} : std::vector<IrreducibilityProof>{};
  return {};
}

std::vector<KeyLineSet> SearchResult::minimal() const {
  if (const auto* all = std::get_if<ExhaustiveSearch>(&detail)) {
    std::vector<KeyLineSet> smallest;
    for (const KeyLineSet& set : all->irreducible)
      if (set.size() == all->irreducible.front().size()) smallest.push_back(set);
    return smallest;
  }
  if (const auto* minimal = std::get_if<MinimalSearch>(&detail))
    return minimal->best ? std::vector<KeyLineSet>{*minimal->best} : std::vector<KeyLineSet>{};
  const auto& irreducible = std::get<IrreducibleSearch>(detail);
  if (!irreducible.size.proven || irreducible.found.empty()) return {};
  return {irreducible.found.front().set};
}

std::optional<std::size_t> SearchResult::minimumSize() const {
  if (const auto* all = std::get_if<ExhaustiveSearch>(&detail)) {
    if (all->irreducible.empty()) return std::nullopt;
    return all->irreducible.front().size();
  }
  if (!proven()) return std::nullopt;
  return upperBound();
}

const SizeBounds* SearchResult::sizeBounds() const {
  if (const auto* irreducible = std::get_if<IrreducibleSearch>(&detail)) return &irreducible->size;
  if (const auto* minimal = std::get_if<MinimalSearch>(&detail)) return &minimal->size;
  return nullptr;
}

std::optional<std::size_t> SearchResult::upperBound() const {
  if (const auto* irreducible = std::get_if<IrreducibleSearch>(&detail)) {
    if (irreducible->found.empty()) return std::nullopt;
    return irreducible->found.front().set.size();
  }
  if (const auto* minimal = std::get_if<MinimalSearch>(&detail)) {
    if (!minimal->best) return std::nullopt;
    return minimal->best->size();
  }
  return std::nullopt;
}

std::optional<std::size_t> SearchResult::gap() const {
  const SizeBounds* size = sizeBounds();
  const auto upper = upperBound();
  if (size == nullptr || !upper || !size->lower_bound) return std::nullopt;
  return *upper - *size->lower_bound;
}

bool SearchResult::proven() const {
  const SizeBounds* size = sizeBounds();
  return size != nullptr && size->proven;
}

std::vector<KeyLineSet> SearchResult::candidates() const {
  std::vector<KeyLineSet> sets = minimal();
  for (std::vector<KeyLineSet> more : {irreducible(), satisficing()})
    for (KeyLineSet& set : more)
      if (std::find(sets.begin(), sets.end(), set) == sets.end()) sets.push_back(std::move(set));
  std::stable_sort(sets.begin(), sets.end(),
                   [](const KeyLineSet& a, const KeyLineSet& b) { return a.size() < b.size(); });
  return sets;
}

KeyLineSet forcedKeyLines(const Network& network, const SearchOptions& options) {
  return search::forcedKeyLinesOf(network, options);
}

SearchResult searchKeyLineSets(const Network& network, const SearchOptions& options) {
  switch (options.mode) {
    case SearchMode::Irreducible: return search::searchIrreducible(network, options);
    case SearchMode::Minimal: return search::searchMinimal(network, options);
    case SearchMode::All: break;
  }
  return searchAll(network, options);
}

}  // namespace cedplan
