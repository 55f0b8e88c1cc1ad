#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/progress.hpp"

namespace cedplan {

enum class SearchMode {
  All,          // Procedure 5.2 top-down over one-smaller subsets (exponential; small networks)
  Irreducible,  // greedy descents from E, each result with an irreducibility proof
  Minimal,      // a smallest satisficing set with a proof of minimality, or the best set and a gap
};

[[nodiscard]] const char* toString(SearchMode mode);
[[nodiscard]] std::optional<SearchMode> parseSearchMode(std::string_view text);

struct SearchOptions {
  SearchMode mode = SearchMode::All;
  BoundMethod method = BoundMethod::Faithful;
  bool capacity_rows = true;           // lp: |P| <= B*V*V rows (--no-capacity-rows drops them)
  std::optional<double> time_limit_s;  // stop and mark the result incomplete (machine-speed dependent)
  // Deterministic work budget: stop (like the time limit) once this many units of work were
  // done, a unit being one Theorem 5.1 test or one hitting-set branch-and-bound node (minimal).
  // The same network and options give the same result whatever the machine load or thread count.
  // Given without time_limit_s, the scalable modes have no wall-clock limit.
  std::optional<std::uint64_t> work_limit;
  // --mode all refuses networks with more lines than this unless forced.
  std::size_t max_lines_for_all = 24;
  bool force = false;
  // Scalable modes only (irreducible, minimal):
  bool deployable = false;      // only key sets every line of which has a Definition 6.6 deployment
  std::size_t threads = 2;      // worker threads (1 = sequential); results do not depend on it
  // Wall-clock limit when neither time_limit_s nor work_limit is set, so that minimal always
  // ends with a proof or a gap.
  double default_time_limit_s = 50.0;
  // Cap on what the minimal search stores (its cores, one bitset each); on reaching it the
  // search stops with the best set and the gap. Nothing else grows with the number of tests.
  std::size_t memory_cap_bytes = std::size_t{64} << 20;
  // Sets tested so far (stage Search; total 2^L for mode all, unknown otherwise); a stop request
  // ends the search like the time limit, with the result marked interrupted.
  Progress progress;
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

// Definition 5.2 / Procedure 5.2 result.
struct SearchResult {
  bool complete = true;                   // false when stopped by the time limit, work budget or memory cap
  bool interrupted = false;               // stopped by options.progress (then not complete, not proven)
  std::uint64_t tested = 0;               // number of sets the Theorem 5.1 test ran on
  std::vector<KeyLineSet> satisficing;    // every satisficing set found (mode all); the
                                          // satisficing sets reported (scalable modes)
  std::vector<KeyLineSet> irreducible;    // satisficing, no satisficing one-smaller subset
  std::vector<KeyLineSet> minimal;        // the smallest irreducible sets (mode all); the best
                                          // set found (mode minimal, proven or not)
  std::optional<std::size_t> minimum_size;  // set only when the minimum is known
  std::string note;                       // e.g. what pruning means for a non-monotone test

  // Scalable modes only.
  bool proven = false;                    // minimal: minimal[0] is proven smallest (w.r.t. the test)
  std::optional<std::size_t> lower_bound;  // proven: every satisficing set has at least this size
  std::optional<std::size_t> upper_bound;  // size of the best set found
  std::optional<std::size_t> gap;          // upper_bound - lower_bound
  std::vector<LineIndex> forced;           // lines in every satisficing set (proven, see note)
  std::vector<IrreducibilityProof> proofs;  // one per entry of `irreducible`, same order
};

// Why a search with these options should not run (e.g. 2^L hopeless), or nothing.
// Mode all only; the scalable modes always run (within their time limit).
[[nodiscard]] std::optional<std::string> searchRefusal(const Network& network,
                                                       const SearchOptions& options);

// Dispatch by options.mode. Mode all: Procedure 5.2, top-down search from E over one-smaller
// subsets (Lemma 5.2). Irreducible / minimal: see src/analysis/key_line_search_*.cpp.
[[nodiscard]] SearchResult searchKeyLineSets(const Network& network, const SearchOptions& options);

}  // namespace cedplan
