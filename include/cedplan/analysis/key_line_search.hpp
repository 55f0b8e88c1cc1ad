#pragma once
#include "cedplan/model/enum_names.hpp"
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/options.hpp"
#include "cedplan/model/progress.hpp"

namespace cedplan {

enum class SearchMode {
  All,          // Procedure 5.2 top-down over one-smaller subsets (exponential; small networks)
  Irreducible,  // greedy descents from E, each result with an irreducibility proof
  Minimal,      // a smallest satisficing set with a proof of minimality, or the best set and a gap
};

template <>
struct EnumNames<SearchMode> {
  static constexpr std::array<EnumName<SearchMode>, 3> entries{{{SearchMode::All, "all"}, {SearchMode::Irreducible, "irreducible"}, {SearchMode::Minimal, "minimal"}}};
};

struct SearchOptions {
  SearchMode mode = SearchMode::All;
  BoundOptions bounds;                 // the Theorem 5.1 test (method, lp capacity rows)
  std::optional<double> time_limit;    // s; stop and mark the result incomplete (machine-speed dependent)
  // Deterministic work budget: stop (like the time limit) once this many units of work were
  // done, a unit being one Theorem 5.1 test or one hitting-set branch-and-bound node (minimal).
  // The same network and options give the same result whatever the machine load or thread count.
  // Given without time_limit, the scalable modes have no wall-clock limit.
  std::optional<std::uint64_t> search_budget;
  bool force = false;                  // mode all: run even where 2^L subsets are hopeless
  // Scalable modes only (irreducible, minimal):
  bool deployable = false;      // only key sets every line of which has a Definition 6.6 deployment
  std::size_t threads = 2;      // worker threads (1 = sequential); results do not depend on it
  // Lines an outside proof puts in every satisficing set of `known_forced_network` (the nonlinear
  // witnesses of simulation/key_line_witness.hpp): forced without a test, and reported as such.
  // A search of any other network object (a remedy's modified copy) ignores them, unless its
  // caller has shown that the proof carries over and points this at the copy.
  std::vector<LineIndex> known_forced;
  const Network* known_forced_network = nullptr;
  // Not on the command line:
  std::size_t max_lines_for_all = 24;  // mode all refuses networks with more lines unless forced
  // Wall-clock limit when neither time_limit nor search_budget is set, so that minimal always
  // ends with a proof or a gap.
  double default_time_limit = 50.0;
  // Cap on what a search stores: the minimal search's cores (one bitset each; on reaching it the
  // search stops with the best set and the gap) and mode all's tested sets (it stops with the
  // lists so far). Nothing else grows with the number of tests.
  std::size_t memory_cap_bytes = std::size_t{64} << 20;
  // Sets tested so far (stage Search; total 2^L for mode all, unknown otherwise); a stop request
  // ends the search like the time limit, with the result marked interrupted.
  Progress progress;

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    visit(OptionInfo{"mode", "Key line set search: Procedure 5.2 (all) or the scalable searches with proofs"}, self.mode);
    BoundOptions::forEachOption(self.bounds, visit);
    visit(OptionInfo{"deployable", "Only key sets that admit a Definition 6.6 placement"}, self.deployable);
    forEachLimit(self, visit);
  }
  // The options that bound the work of a search (also those of design's search).
  template <class Self, class Visitor>
  static void forEachLimit(Self& self, Visitor&& visit) {
    visit(OptionInfo{"threads", "Search worker threads (results do not depend on it)", OptionRule::atLeast(1)},
          self.threads);
    visit(OptionInfo{"time_limit", "Stop the search after S seconds (result marked incomplete; machine-speed dependent)",
                     OptionRule::positive()},
          self.time_limit);
    visit(OptionInfo{"search_budget",
                     "Stop the search after N units of work (tests + B&B nodes): reproducible, no wall-clock default",
                     OptionRule::atLeast(1)},
          self.search_budget);
    visit(OptionInfo{"force", "Run mode all even where 2^L subsets are hopeless"}, self.force);
  }
};

// Why a search ended before answering its question (SearchSummary::stopped_by).
enum class SearchStop {
  None,         // it ran to completion: the result says all it claims
  TimeLimit,    // SearchOptions::time_limit (or default_time_limit) passed
  WorkBudget,   // SearchOptions::search_budget spent
  MemoryCap,    // SearchOptions::memory_cap_bytes of stored cores reached (minimal)
  Interrupted,  // SearchOptions::progress asked to stop
};
template <>
struct EnumNames<SearchStop> {
  static constexpr std::array<EnumName<SearchStop>, 5> entries{{{SearchStop::None, "none"}, {SearchStop::TimeLimit, "time_limit"}, {SearchStop::WorkBudget, "work_budget"}, {SearchStop::MemoryCap, "memory_cap"}, {SearchStop::Interrupted, "interrupted"}}};
};

// One line of an irreducibility proof: the Theorem 5.1 test of set \ {line} failed.
struct RemovalCheck {
  LineIndex line;
  bool satisficing = false;  // verdict of the test without `line` (false in a proof)
};

// Proof that no single line can be removed from `set`: one failing test per line of the set.
struct IrreducibilityProof {
  KeyLineSet set;
  std::vector<RemovalCheck> removals;  // one per line of `set`, in line order
};

// What every search mode reports: why it stopped, and the work it did.
struct SearchSummary {
  SearchStop stopped_by = SearchStop::None;
  std::uint64_t tested = 0;       // Theorem 5.1 tests run
  std::uint64_t nodes = 0;        // hitting-set branch-and-bound nodes (minimal)
  std::size_t cores = 0;          // failing cores stored (minimal)
  std::size_t undeployable = 0;   // irreducible sets found but not deployable (irreducible, deployable)
  bool everything_fails = false;  // E itself fails: no key line set is satisficing (scalable modes)
  // --deployable, minimal mode: the lines no key set can deploy (a network-bus end, Definition
  // 6.6) that every satisficing set needs; non-empty means no deployable set is satisficing.
  std::vector<LineIndex> needed_undeployable;
  // --deployable, minimal mode: forced lines whose ends both carry other forced lines (or are
  // otherwise refused as CED ends), so that no key set containing the forced lines deploys them
  // (a CED inverter enforces exactly one line); non-empty means no deployable set is satisficing,
  // and no inverter added at a network bus changes that.
  std::vector<LineIndex> needed_crowded;
  bool placeable_fail = false;  // --deployable: keying every placeable line is not satisficing either

  [[nodiscard]] bool complete() const { return stopped_by == SearchStop::None; }
  [[nodiscard]] bool interrupted() const { return stopped_by == SearchStop::Interrupted; }
};

// Mode all (Procedure 5.2): every satisficing set the top-down walk reached, and the irreducible
// ones among them (whose one-smaller subsets all fail), both by size then line order.
struct ExhaustiveSearch {
  std::vector<KeyLineSet> satisficing;
  std::vector<KeyLineSet> irreducible;
};

// What the scalable modes prove about the size of a satisficing set.
struct SizeBounds {
  std::vector<LineIndex> forced;           // lines in every satisficing set (see the note)
  std::optional<std::size_t> lower_bound;  // every satisficing set has at least this size
  bool proven = false;                     // the best set's size equals lower_bound
};

// Mode irreducible: greedy descents, each result with its irreducibility proof (best first).
struct IrreducibleSearch {
  SizeBounds size;
  std::vector<IrreducibilityProof> found;
};

// Mode minimal: a smallest satisficing set (proven) or the best found and the gap.
struct MinimalSearch {
  SizeBounds size;
  std::optional<KeyLineSet> best;
  std::optional<IrreducibilityProof> proof;  // of `best`, when its descent finished
};

// Definition 5.2 / Procedure 5.2 result: the shared summary and the mode's own answer. The
// views below are the lists of SPEC §11 (the same names in every mode's JSON).
struct SearchResult {
  SearchSummary summary;
  std::variant<ExhaustiveSearch, IrreducibleSearch, MinimalSearch> detail;

  [[nodiscard]] bool complete() const { return summary.complete(); }
  [[nodiscard]] bool interrupted() const { return summary.interrupted(); }
  [[nodiscard]] std::uint64_t tested() const { return summary.tested; }
  // all: the walk's satisficing sets; scalable modes: the sets reported.
  [[nodiscard]] std::vector<KeyLineSet> satisficing() const;
  // all: no satisficing one-smaller subset; scalable modes: with a proof (proofs(), same order).
  [[nodiscard]] std::vector<KeyLineSet> irreducible() const;
  // all: the smallest irreducible sets; irreducible: the best when proven smallest; minimal:
  // the best set found (proven or not).
  [[nodiscard]] std::vector<KeyLineSet> minimal() const;
  [[nodiscard]] std::optional<std::size_t> minimumSize() const;  // when the minimum is known
  [[nodiscard]] std::vector<IrreducibilityProof> proofs() const;
  [[nodiscard]] const SizeBounds* sizeBounds() const;            // scalable modes, else null
  [[nodiscard]] std::optional<std::size_t> upperBound() const;   // size of the best set found
  [[nodiscard]] std::optional<std::size_t> gap() const;          // upper - lower bound
  [[nodiscard]] bool proven() const;                              // scalable modes: the minimum is proven
  // Every set a design may choose from, smallest first (the minimal, irreducible and
  // satisficing sets above, each once).
  [[nodiscard]] std::vector<KeyLineSet> candidates() const;
};

// Mode all on more than max_lines_for_all lines without force: 2^L tests are hopeless, so it
// should not run (the CLI says so). The scalable modes always run (within their limits).
[[nodiscard]] bool searchIsHopeless(const Network& network, const SearchOptions& options);

// Dispatch by options.mode. Mode all: Procedure 5.2, top-down search from E over one-smaller
// subsets (Lemma 5.2). Irreducible / minimal: see src/analysis/key_line_search_*.cpp.
[[nodiscard]] SearchResult searchKeyLineSets(const Network& network, const SearchOptions& options);

// The lines every satisficing key set contains (E minus the line fails the monotone test; L
// tests), as the scalable searches report them in SizeBounds::forced. Within options' limits:
// a line whose test was skipped is not claimed, so the result is always a subset.
[[nodiscard]] KeyLineSet forcedKeyLines(const Network& network, const SearchOptions& options);

}  // namespace cedplan
