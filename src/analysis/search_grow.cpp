#include "analysis/search_grow.hpp"

namespace cedplan::search {

LineBits growFailing(SetTester& tester, LineBits m, const std::vector<std::size_t>& order, const Deadline& deadline) {
  std::vector<std::size_t> candidates;
  for (const std::size_t l : order)
    if (!m.test(l)) candidates.push_back(l);
  bool last_added = true;
  std::size_t i = 0;
  std::vector<LineBits> sets;
  std::uint64_t work = 0;  // tests run here, on top of what `deadline` was settled to
  while (i < candidates.size()) {
    if (deadline.passed(work)) break;
    const std::size_t e1 = candidates[i];
    LineBits with_e1 = m;
    with_e1.set(e1);
    if (i + 1 == candidates.size()) {
      if (!tester.relaxed(with_e1, 0)) m = std::move(with_e1);
      break;
    }
    const std::size_t e2 = candidates[i + 1];
    sets.assign(2, with_e1);
    if (last_added) {
      sets[1].set(e2);  // M + e1 + e2
    } else {
      sets[1] = m;      // M + e2
      sets[1].set(e2);
    }
    const std::vector<char> ok = tester.relaxedBatch(sets);
    work += 2;
    const bool a = ok[0] != 0;
    const bool b = ok[1] != 0;
    if (last_added) {
      if (a) {          // e1 rejected; M + e1 + e2 passing says nothing about e2 on M
        i += 1;
        last_added = false;
      } else if (!b) {  // both added
        m = std::move(sets[1]);
        i += 2;
      } else {          // e1 added, M + e1 + e2 passes: e2 rejected
        m = std::move(with_e1);
        i += 2;
        last_added = false;
      }
    } else {
      if (a && b) {  // both rejected
        i += 2;
      } else if (a) {  // e1 rejected, M + e2 fails: e2 added
        m = std::move(sets[1]);
        i += 2;
        last_added = true;
      } else if (b) {  // e1 added; M + e1 + e2 contains the passing M + e2: e2 rejected
        m = std::move(with_e1);
        i += 2;
        last_added = true;
      } else {         // e1 added; e2 undecided on the new base
        m = std::move(with_e1);
        i += 1;
        last_added = true;
      }
    }
  }
  return m;
}

}  // namespace cedplan::search
