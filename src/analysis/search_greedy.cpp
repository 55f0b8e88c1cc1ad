#include "analysis/search_greedy.hpp"

#include <algorithm>
#include <numeric>

namespace cedplan::search {

LineBits forcedLines(SetTester& tester) {
  const std::size_t num_lines = tester.numLines();
  std::vector<LineBits> sets(num_lines, LineBits::all(num_lines));
  for (std::size_t l = 0; l < num_lines; ++l) sets[l].reset(l);
  const std::vector<char> ok = tester.relaxedBatch(sets);
  LineBits forced(num_lines);
  for (std::size_t l = 0; l < num_lines; ++l)
    if (ok[l] == 0) forced.set(l);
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
