#include "analysis/search_greedy.hpp"

#include <algorithm>
#include <numeric>

namespace cedplan::search {

LineBits forcedLines(SetTester& tester, const Deadline& deadline) {
  const std::size_t num_lines = tester.numLines();
  LineBits forced(num_lines);
  std::vector<char> is_forced(num_lines, 0);
  // One test per line (E minus that line): L tests, each looking at the deadline first, so that a
  // time limit or an interrupt ends the batch within one test (issue 15: 5000 lp tests used to
  // run past --time-limit 1 by seconds). A line whose test was skipped is not claimed forced:
  // the result stays a subset of the lines in every satisficing set, so every bound built on it
  // holds. The work budget is settled before the batch, so the budget part is deterministic.
  // Only lines that can be forced are tested (lp, kvl: those beyond pmax with no key line), and
  // not those an outside proof already forces.
  for (const std::size_t l : tester.knownForced().indices()) is_forced[l] = 1;
  const std::vector<std::size_t> candidates = tester.forcedCandidates().without(tester.knownForced()).indices();
  tester.pool().run(candidates.size(), [&](std::size_t i, std::size_t worker) {
    if (deadline.passed()) return;
    const std::size_t l = candidates[i];
    LineBits set = LineBits::all(num_lines);
    set.reset(l);
    is_forced[l] = tester.relaxed(set, worker) || tester.aborted() ? 0 : 1;
  });
  for (std::size_t l = 0; l < num_lines; ++l)
    if (is_forced[l] != 0) forced.set(l);
  return forced;
}

std::vector<std::vector<std::size_t>> descentOrders(const Network& network) {
  std::vector<std::size_t> by_index(network.numLines());
  std::iota(by_index.begin(), by_index.end(), std::size_t{0});
  std::vector<std::size_t> by_pmax = by_index;
  std::stable_sort(by_pmax.begin(), by_pmax.end(), [&](std::size_t a, std::size_t b) {
    return network.line(LineIndex{a}).pmax > network.line(LineIndex{b}).pmax;
  });
  return {by_index, by_pmax};
}

Descent descend(SetTester& tester, Test test, LineBits start, const std::vector<std::size_t>& order,
                std::size_t worker, const Deadline& deadline) {
  const auto passes = [&](const LineBits& s) {
    return test == Test::Target ? tester.target(s, worker) : tester.relaxed(s, worker);
  };
  Descent d{std::move(start), {}, false};
  std::uint64_t work = 0;  // this descent's own tests (Deadline: counted per descent)
  for (;;) {
    bool dropped = false;
    d.removals.clear();
    for (const std::size_t l : order) {
      if (!d.set.test(l)) continue;
      if (deadline.passed(work)) return d;
      LineBits smaller = d.set;
      smaller.reset(l);
      ++work;
      if (passes(smaller)) {
        d.set = std::move(smaller);
        dropped = true;
        d.removals.clear();
      } else if (tester.aborted()) {
        return d;  // cut short: not a failing removal, and no proof
      } else {
        d.removals.push_back({LineIndex{l}, false});
      }
    }
    // A round that dropped nothing tested every line against the final set.
    if (!dropped) break;
  }
  std::sort(d.removals.begin(), d.removals.end(),
            [](const RemovalCheck& a, const RemovalCheck& b) { return a.line < b.line; });
  d.proven = true;
  return d;
}

IrreducibilityProof toProof(const Descent& descent) { return {descent.set.toKeySet(), descent.removals}; }

}  // namespace cedplan::search
