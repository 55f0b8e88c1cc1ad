#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

enum class SearchMode { All };

struct SearchOptions {
  SearchMode mode = SearchMode::All;
  BoundMethod method = BoundMethod::Faithful;
  std::optional<double> time_limit_s;  // stop and mark the result incomplete
  // --mode all refuses networks with more lines than this unless forced.
  std::size_t max_lines_for_all = 24;
  bool force = false;
};

// Definition 5.2 / Procedure 5.2 result.
struct SearchResult {
  bool complete = true;                   // false when stopped by the time limit
  std::uint64_t tested = 0;               // number of sets the Theorem 5.1 test ran on
  std::vector<KeyLineSet> satisficing;    // every satisficing set found
  std::vector<KeyLineSet> irreducible;    // satisficing, no satisficing one-smaller subset
  std::vector<KeyLineSet> minimal;        // the smallest irreducible sets
  std::optional<std::size_t> minimum_size;
  std::string note;                       // e.g. what pruning means for a non-monotone test
};

// Why a search with these options should not run (e.g. 2^L hopeless), or nothing.
[[nodiscard]] std::optional<std::string> searchRefusal(const Network& network,
                                                       const SearchOptions& options);

// Procedure 5.2: top-down search from E over one-smaller subsets (Lemma 5.2).
[[nodiscard]] SearchResult searchKeyLineSets(const Network& network, const SearchOptions& options);

}  // namespace cedplan
