#pragma once
// Private: growing a failing set to a maximal failing one (the minimal search's cores).
#include <vector>

#include "analysis/search_context.hpp"

namespace cedplan::search {

// From `failing` (Q fails on it) add the lines of `order` one at a time, keeping each whose
// addition still fails Q. Any Q-failing set M yields the core E \ M: Q is monotone, so every
// subset of M fails, i.e. every satisficing set has a line outside M. Growing M shrinks the
// core; stopping early (deadline) leaves a valid, larger core. Two tests run at a time: the
// next line alone and, speculatively, the next two together (after an addition) or the next
// line alone from the same base (after a rejection); the decisions equal the one-at-a-time
// ones, and the tests run do not depend on the number of threads.
[[nodiscard]] LineBits growFailing(SetTester& tester, LineBits failing, const std::vector<std::size_t>& order,
                                   const Deadline& deadline);

}  // namespace cedplan::search
