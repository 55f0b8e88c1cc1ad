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
  Deadline deadline(wallClockLimit(options), options.work_limit, options.progress);
  WorkerPool pool(options.threads);
  SetTester tester(network, options, pool);
  SearchResult result;
  result.note = "irreducible with respect to the " + std::string(toString(options.method)) + " Theorem 5.1 test";
  if (options.method == BoundMethod::Faithful)
    result.note += " (not monotone: the proof shows that no single line can be removed; forced lines and "
                   "the lower bound come from the tightened test, which every faithful-satisficing set passes)";
  else
    result.note += " (monotone: no proper subset is satisficing)";

  const LineBits everything = LineBits::all(num_lines);
  if (!tester.relaxed(everything, 0)) {
    result.note += "; E itself fails, so no key line set is satisficing";
    result.tested = tester.tested();
    return result;
  }
  const LineBits forced = forcedLines(tester);
  for (const std::size_t l : forced.indices()) result.forced.push_back(LineIndex{l});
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
  std::size_t undeployable = 0;
  deadline.settle(tester.tested());
  for (Descent& d : found) {
    if (!d.proven) {
      result.complete = false;
      continue;
    }
    if (test == Test::Relaxed && !tester.target(d.set, 0)) {
      ++undeployable;
      continue;
    }
    if (std::none_of(kept.begin(), kept.end(), [&](const Descent& k) { return k.set == d.set; }))
      kept.push_back(std::move(d));
  }
  std::sort(kept.begin(), kept.end(), [](const Descent& a, const Descent& b) { return bySizeThenLines(a.set, b.set); });
  for (const Descent& d : kept) {
    result.irreducible.push_back(d.set.toKeySet());
    result.satisficing.push_back(d.set.toKeySet());
    result.proofs.push_back(toProof(d));
  }
  result.lower_bound = lower;
  if (!kept.empty()) {
    result.upper_bound = kept.front().set.count();
    result.lower_bound = std::min(lower, *result.upper_bound);
    result.gap = *result.upper_bound - *result.lower_bound;
    if (*result.gap == 0) {
      result.proven = true;
      result.minimal.push_back(kept.front().set.toKeySet());
      result.minimum_size = *result.upper_bound;
    }
  }
  if (undeployable > 0)
    result.note += "; " + std::to_string(undeployable) + " irreducible set(s) found were not deployable";
  result.interrupted = !result.complete && deadline.interrupted();
  if (!result.complete)
    result.note += std::string("; stopped by ") + deadline.stopReason() + " before a descent finished";
  result.tested = tester.tested();
  return result;
}

}  // namespace cedplan::search
