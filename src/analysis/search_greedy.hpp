#pragma once
// Private: forced lines, greedy descents and irreducibility proofs (scalable search modes).
#include <optional>
#include <vector>

#include "analysis/search_context.hpp"

namespace cedplan::search {

// Lines e with Q(E \ {e}) false. Q is monotone, so every set without e is a subset of
// E \ {e} and fails Q, hence P: each such line is in every satisficing set (for faithful
// via P => Q). One batch of L tests, each skipped once `deadline` has passed (time limit or
// interrupt): a skipped line is not claimed, so the result is a subset of the forced lines.
[[nodiscard]] LineBits forcedLines(SetTester& tester, const Deadline& deadline);

// Heuristic removal orders for the descents: line order, and lines with the largest pmax
// first (a large limit is the easiest to meet without enforcing it), ties by line order.
[[nodiscard]] std::vector<std::vector<std::size_t>> descentOrders(const Network& network);

enum class Test { Target, Relaxed };

struct Descent {
  LineBits set;
  std::vector<RemovalCheck> removals;  // the final round: set \ {line} fails for each line
  bool proven = false;                 // every removal failed (false only if stopped)
};

// Greedy descent from `start` (which passes `test`): drop each line of `order` whose
// removal keeps the test passing, round after round until a round drops nothing; the last
// round, run against the final set, is the proof that no single line can be removed.
// For a monotone test one round suffices (a removal that failed on a larger set fails on
// every subset of it), the second round only records the proof. Runs on one worker; its
// work budget check counts its own tests only (on top of what `deadline` was settled to).
[[nodiscard]] Descent descend(SetTester& tester, Test test, LineBits start,
                              const std::vector<std::size_t>& order, std::size_t worker,
                              const Deadline& deadline);

[[nodiscard]] IrreducibilityProof toProof(const Descent& descent);

}  // namespace cedplan::search
