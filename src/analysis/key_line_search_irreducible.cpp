// search --mode irreducible: greedy descents from E (Lemma 5.2.A: E is satisficing), each
// ending in a round that tests every one-smaller subset of its result and finds all failing
// (search_greedy.hpp): that round is the proof returned with the set. For a monotone test
// (tightened, lp) no proper subset is then satisficing (each lies in a failing one-smaller
// subset): irreducible in the sense of Definition 5.2. For faithful the proof covers the
// one-smaller subsets, Procedure 5.2's own criterion. L tests per descent round, no memory
// beyond the current set.
#include <algorithm>
#include <string>

#include "analysis/search_context.hpp"
#include "analysis/search_greedy.hpp"
#include "analysis/search_hitting_set.hpp"
#include "analysis/search_modes.hpp"

namespace cedplan::search {

SearchResult searchIrreducible(const Network& network, const SearchOptions& options) {
  const std::size_t num_lines = network.numLines();
  Deadline deadline(wallClockLimit(options), options.search_budget, options.progress);
  WorkerPool pool(options.threads);
  SetTester tester(network, options, pool);
  SearchResult result;
  IrreducibleSearch& out = result.detail.emplace<IrreducibleSearch>();
  const LineBits everything = LineBits::all(num_lines);
  if (!tester.relaxed(everything, 0) && !tester.aborted()) {
    result.summary.everything_fails = true;
    result.summary.tested = tester.tested();
    return result;
  }
  const LineBits forced = forcedLines(tester, deadline);
  for (const std::size_t l : forced.indices()) out.size.forced.push_back(LineIndex{l});
  const std::size_t lower =
      forced.count() + (tester.cyclesMustBeHit() ? cyclomaticNumber(network, forced.complement()) : 0);

  // Descend under P from E when E passes P; with --deployable E rarely does, then descend under
  // Q and keep the deployable results (their Q proofs are P proofs: P => Q).
  const Test test = tester.target(everything, 0) ? Test::Target : Test::Relaxed;
  deadline.settle(tester.tested());  // each descent adds its own tests (see Deadline)
  const auto orders = descentOrders(network);
  std::vector<Descent> found(orders.size());
  pool.run(orders.size(), [&](std::size_t i, std::size_t worker) {
    found[i] = descend(tester, test, everything, orders[i], worker, deadline);
  });
  std::vector<Descent> kept;
  bool complete = true;
  deadline.settle(tester.tested());
  for (Descent& d : found) {
    if (!d.proven) {
      complete = false;
      continue;
    }
    if (test == Test::Relaxed && !tester.target(d.set, 0)) {
      if (tester.aborted()) {
        complete = false;
        continue;
      }
      ++result.summary.undeployable;
      continue;
    }
    if (std::none_of(kept.begin(), kept.end(), [&](const Descent& k) { return k.set == d.set; }))
      kept.push_back(std::move(d));
  }
  std::sort(kept.begin(), kept.end(), [](const Descent& a, const Descent& b) { return bySizeThenLines(a.set, b.set); });
  for (const Descent& d : kept) out.found.push_back(toProof(d));
  out.size.lower_bound = kept.empty() ? lower : std::min(lower, kept.front().set.count());
  out.size.proven = !kept.empty() && *out.size.lower_bound == kept.front().set.count();
  if (!complete) result.summary.stopped_by = deadline.stopReason();
  result.summary.tested = tester.tested();
  return result;
}

}  // namespace cedplan::search
