#pragma once
// Private: smallest hitting sets of the cores collected by the minimal search.
//
// A core is a set of lines every satisficing set intersects. A hitting set of all cores
// (containing the forced lines, and for faithful/tightened leaving an acyclic rest: every
// cycle is an implicit core, Lemma 5.1) is a candidate; its least size is a lower bound on the
// size of every satisficing set, since every satisficing set is such a hitting set.
#include <cstdint>
#include <optional>
#include <vector>

#include "analysis/search_bits.hpp"
#include "analysis/search_context.hpp"

namespace cedplan::search {

struct HittingSetProblem {
  const Network* network = nullptr;
  LineBits fixed;               // in every hitting set (the forced lines)
  bool acyclic_rest = false;    // the lines outside the set must form a forest
  std::vector<LineBits> cores;  // each must be intersected
};

// Cyclomatic number of the graph (V, lines): |lines| - |V| + components; the least number of
// lines to remove to leave a forest.
[[nodiscard]] std::size_t cyclomaticNumber(const Network& network, const LineBits& lines);

enum class HittingOutcome { Found, None, Stopped };

struct HittingSearch {
  HittingOutcome outcome = HittingOutcome::Stopped;
  LineBits set;             // when Found: size <= limit, the first in the search order
  std::uint64_t nodes = 0;  // branch-and-bound nodes visited
};

// Depth-first branch and bound for a hitting set of size <= limit. Bound at a node with
// chosen lines X and excluded lines Y: |X| + max(a packing of uncovered cores disjoint on their
// free lines, the cyclomatic number of E \ X); each packed core needs its own line, and the
// rest E \ X needs that many more key lines to become a forest. Branching on an uncovered core
// (fewest free lines) or, once all are hit, on a cycle of E \ X: child i takes its i-th free
// line and excludes the earlier ones, so the children partition the hitting sets of the node.
// Deterministic; stops (Stopped) at the deadline (the work budget counts its nodes on top of
// what `deadline` was settled to).
[[nodiscard]] HittingSearch findHittingSet(const HittingSetProblem& problem, std::size_t limit,
                                           const Deadline& deadline);

}  // namespace cedplan::search
