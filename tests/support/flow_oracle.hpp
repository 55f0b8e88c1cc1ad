#pragma once
// Independent oracles for the Procedure 5.1 / 5.2 tests: exact line flows of a radial network
// for given injections, feasible operating points of the range box, and brute-force search.
#include <cstddef>
#include <optional>
#include <random>
#include <vector>

#include "cedplan/analysis/bound_method.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan::testing {

// Net injections P_G - P_L per bus of a random balanced point of the range box
// (P_G in [pg_min, pg_max], P_L in [0, pl_max], sum zero; an infinite bus absorbs the
// imbalance). Coordinates are drawn at a box corner with probability 2/3 to reach extremes.
// Empty when the repair of the imbalance within the box failed.
[[nodiscard]] std::optional<std::vector<double>> sampleBalancedInjections(const Network& network,
                                                                          std::mt19937_64& rng);

// Exact flow of every line (in its from -> to direction) of a radial network carrying the
// given balanced injections: the flow out of a subtree is the sum of its injections.
[[nodiscard]] std::vector<double> treeFlows(const Network& network, const std::vector<double>& injection);

// True when the lines, in order, form a closed walk visiting each bus once (a simple cycle).
[[nodiscard]] bool formsSimpleCycle(const Network& network, const std::vector<LineIndex>& lines);

// Each line independently with the given probability.
[[nodiscard]] KeyLineSet randomKeySet(std::size_t num_lines, double probability, std::mt19937_64& rng);

// Sets ordered by size, then lexicographically by their line indices.
[[nodiscard]] std::vector<KeyLineSet> sortedBySizeThenLines(std::vector<KeyLineSet> sets);

// Definition 5.2 by exhaustion over all 2^L subsets (L <= 20), using boundLineFlows().
struct BruteForceSearch {
  std::vector<KeyLineSet> satisficing;
  std::vector<KeyLineSet> irreducible;
  std::vector<KeyLineSet> minimal;
};
[[nodiscard]] BruteForceSearch bruteForceSearch(const Network& network, BoundMethod method);

}  // namespace cedplan::testing
