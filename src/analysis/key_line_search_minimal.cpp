// search --mode minimal: a smallest satisficing key line set (Definition 5.2) without
// enumerating the satisficing supersets, by an implicit-hitting-set loop over the monotone
// relaxation Q of the test (search_context.hpp).
//
// Why it is exact. A core is a line set every satisficing set intersects. Valid cores:
//  - every cycle, for faithful and tightened (a key-free cycle fails Procedure 5.1, Lemma 5.1);
//  - E \ M for a set M failing Q (Q monotone: every subset of M fails Q, hence P);
//  - E \ S for a set S failing P but passing Q, when S is a smallest hitting set of the cores
//    so far: a satisficing set inside S is S itself (fails) or smaller than the least hitting
//    set (impossible). This is how non-monotone targets (faithful, --deployable) stay exact.
// The forced lines (search_greedy.hpp) belong to every satisficing set. So the least size of a
// hitting set of the cores that contains the forced lines is a lower bound, raised one size at
// a time (bottom-up by size: no hitting set of size k exists => none of size k satisfices). A
// smallest hitting set that passes P is a smallest satisficing set. Greedy descents provide
// the first upper bound (an irreducible set); lower bound = upper bound ends the search too.
//
// Memory: the cores (one bitset of L bits each) up to options.memory_cap_bytes; no record of
// tested sets is kept. Results do not depend on options.threads (search_grow.hpp).
#include <algorithm>
#include <optional>
#include <string>

#include "analysis/search_context.hpp"
#include "analysis/search_greedy.hpp"
#include "analysis/search_grow.hpp"
#include "analysis/search_hitting_set.hpp"
#include "analysis/search_modes.hpp"

namespace cedplan::search {

namespace {
struct Incumbent {
  std::optional<LineBits> best;
  void offer(const LineBits& set) {
    if (!best || bySizeThenLines(set, *best)) best = set;
  }
  [[nodiscard]] std::size_t size(std::size_t none) const { return best ? best->count() : none; }
};

// Lines outside the incumbent first (likely unneeded: adding them keeps the set failing, so
// the core shrinks towards the lines a solution needs), then the incumbent's lines.
std::vector<std::size_t> growOrder(std::size_t num_lines, const Incumbent& incumbent) {
  std::vector<std::size_t> order;
  for (std::size_t l = 0; l < num_lines; ++l)
    if (!incumbent.best || !incumbent.best->test(l)) order.push_back(l);
  if (incumbent.best)
    for (const std::size_t l : incumbent.best->indices()) order.push_back(l);
  return order;
}

// Upper bound from a set passing Q: descend under Q, keep the result if it passes P.
void descendInto(SetTester& tester, const LineBits& start, Incumbent& incumbent, const Deadline& deadline) {
  const auto orders = descentOrders(tester.network());
  std::vector<Descent> found(orders.size());
  tester.pool().run(orders.size(), [&](std::size_t i, std::size_t worker) {
    found[i] = descend(tester, Test::Relaxed, start, orders[i], worker, deadline);
    if (!tester.targetIsRelaxation() && !tester.target(found[i].set, worker)) found[i].proven = false;
  });
  for (const Descent& d : found)
    if (d.proven || tester.targetIsRelaxation()) incumbent.offer(d.set);
}

// Rounds of the bottom-up start: each keys every line the last round's bounds left over pmax.
constexpr std::size_t kAscentRounds = 8;

// A satisficing set bottom-up, for a first upper bound that costs a few tests where satisficing
// sets are small (a top-down descent from E costs |E| tests): from the empty set, key the lines
// over pmax (within the universe) until Q passes, then check P. nullopt if a round adds nothing
// or the rounds run out.
template <class Settle>
std::optional<LineBits> ascend(SetTester& tester, const LineBits& universe, Deadline& deadline, const Settle& settle) {
  // From the lines an outside proof forces (in every satisficing set): keying them first leaves
  // fewer lines over pmax than the key-free bounds do.
  LineBits set = tester.knownForced().without(universe.complement());
  for (std::size_t round = 0; round < kAscentRounds && !deadline.passed(); ++round) {
    const LineBits failing =
        round == 0 && tester.perLineMonotone() && set == tester.knownForced() ? tester.forcedCandidates() : tester.failingLines(set, 0);
    settle();  // one test, on this thread: the budget counts it deterministically
    if (failing.none()) return tester.target(set, 0) ? std::optional<LineBits>(set) : std::nullopt;
    const LineBits added = failing.without(universe.complement());
    if (added.none()) return std::nullopt;
    set |= added;
  }
  return std::nullopt;
}

}  // namespace

KeyLineSet forcedKeyLinesOf(const Network& network, const SearchOptions& options) {
  Deadline deadline(wallClockLimit(options), options.search_budget, options.progress);
  WorkerPool pool(options.threads);
  SetTester tester(network, options, pool);
  return forcedLines(tester, deadline).toKeySet();
}

SearchResult searchMinimal(const Network& network, const SearchOptions& options) {
  const std::size_t num_lines = network.numLines();
  const double limit = wallClockLimit(options);
  Deadline deadline(limit, options.search_budget, options.progress);
  WorkerPool pool(options.threads);
  SetTester tester(network, options, pool);
  std::uint64_t nodes = 0;  // hitting-set branch-and-bound nodes
  // Record the work done so far; only here, between batches (see Deadline).
  const auto settle = [&] { deadline.settle(tester.tested() + nodes); };
  SearchResult result;
  MinimalSearch& out = result.detail.emplace<MinimalSearch>();

  const LineBits everything = LineBits::all(num_lines);
  if (!tester.relaxed(everything, 0) && !tester.aborted()) {  // Q monotone: no subset of E passes either
    out.size.proven = true;
    result.summary.everything_fails = true;
    result.summary.tested = tester.tested();
    return result;
  }
  // Every deployable set lies within the placeable lines; a forced line outside them, or the
  // placeable lines failing Q, proves that no deployable set is satisficing.
  const LineBits universe = options.deployable ? placeableLines(network) : everything;
  LineBits never = universe.complement();
  const bool universe_fails = options.deployable && !tester.relaxed(universe, 0) && !tester.aborted();
  // The bottom-up start before the forced lines (L tests): a time limit then still leaves a set.
  const std::optional<LineBits> climbed = universe_fails ? std::nullopt : ascend(tester, universe, deadline, settle);
  settle();
  const LineBits forced = universe_fails ? LineBits(num_lines) : forcedLines(tester, deadline);
  for (const std::size_t l : forced.indices()) out.size.forced.push_back(LineIndex{l});
  // Every satisficing set contains the forced lines: a line no superset of them deploys (its
  // ends crowded by forced lines, Definition 6.6) is outside every deployable satisficing set.
  const LineBits crowded =
      options.deployable && !universe_fails ? undeployableBeside(network, forced, universe) : LineBits(num_lines);
  if (universe_fails || forced.intersects(never) || forced.intersects(crowded)) {
    out.size.proven = true;
    result.summary.placeable_fail = universe_fails;
    for (const std::size_t l : forced.indices()) {
      if (never.test(l)) result.summary.needed_undeployable.push_back(LineIndex{l});
      if (crowded.test(l)) result.summary.needed_crowded.push_back(LineIndex{l});
    }
    result.summary.tested = tester.tested();
    return result;
  }

  never |= crowded;

  Incumbent incumbent;
  // Descents start from the bottom-up set when there is one (fewer lines to try removing).
  const LineBits start = climbed ? *climbed : universe;
  const bool start_passes = climbed || tester.target(universe, 0);
  settle();
  if (start_passes) {
    incumbent.offer(start);
    const auto orders = descentOrders(network);
    std::vector<Descent> found(orders.size());
    pool.run(orders.size(), [&](std::size_t i, std::size_t worker) {
      found[i] = descend(tester, Test::Target, start, orders[i], worker, deadline);
    });
    for (const Descent& d : found) incumbent.offer(d.set);
  } else {
    descendInto(tester, universe, incumbent, deadline);
  }

  HittingSetProblem problem{&network, forced, tester.cyclesMustBeHit(), {}};
  std::size_t lower = forced.count() + (problem.acyclic_rest ? cyclomaticNumber(network, forced.complement()) : 0);
  std::size_t core_bytes = 0;
  SearchStop stop = SearchStop::None;
  for (std::uint64_t iteration = 1;; ++iteration) {
    settle();
    if (lower >= incumbent.size(num_lines + 1)) {
      out.size.proven = true;
      break;
    }
    if (deadline.passed()) {
      stop = deadline.stopReason();
      break;
    }
    const HittingSearch hitting = findHittingSet(problem, lower, deadline);
    nodes += hitting.nodes;
    settle();
    if (hitting.outcome == HittingOutcome::Stopped) {
      stop = deadline.stopReason();
      break;
    }
    if (hitting.outcome == HittingOutcome::None) {
      ++lower;  // no hitting set of this size: no satisficing set either
      continue;
    }
    const LineBits& candidate = hitting.set;  // a smallest hitting set: |candidate| == lower
    LineBits core;
    const bool candidate_passes = tester.target(candidate, 0);
    settle();
    if (candidate_passes) {
      incumbent.offer(candidate);
      continue;
    }
    const bool candidate_relaxed = !tester.targetIsRelaxation() && tester.relaxed(candidate, 0);
    settle();
    if (tester.aborted()) {  // a false cut short proves nothing: no core from it
      stop = deadline.stopReason();
      break;
    }
    if (candidate_relaxed) {
      core = candidate.complement();  // P fails, Q passes, candidate smallest: see file comment
    } else {
      const LineBits grown = growFailing(tester, candidate, growOrder(num_lines, incumbent), deadline);
      core = grown.complement();
      settle();
      if (tester.aborted()) {
        stop = deadline.stopReason();
        break;
      }
      // Every one-larger set passes Q (maximal failing): a start for a better upper bound.
      if ((iteration & (iteration - 1)) == 0 && !core.none() && !deadline.passed()) {
        LineBits start = grown;
        start.set(core.indices().front());
        descendInto(tester, start, incumbent, deadline);
      }
    }
    // A deployable satisficing set meets the core inside the placeable lines.
    core = core.without(never);
    if (core.none()) {  // no deployable set meets it: none is satisficing
      out.size.proven = true;
      lower = num_lines + 1;
      break;
    }
    core_bytes += core.bytes();
    problem.cores.push_back(std::move(core));
    if (core_bytes > options.memory_cap_bytes) {
      stop = SearchStop::MemoryCap;
      break;
    }
  }

  result.summary.stopped_by = out.size.proven ? SearchStop::None : stop;
  const std::size_t upper = incumbent.size(num_lines + 1);
  out.size.lower_bound = std::min(lower, upper);
  if (incumbent.best) {
    // Irreducibility proof of the set returned (and a last chance to shrink an unproven one).
    std::optional<std::uint64_t> grace_work;
    if (options.search_budget)
      grace_work = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(kProofGraceShare * static_cast<double>(*options.search_budget)));
    const Deadline grace(kProofGraceShare * limit, grace_work, options.progress);
    Descent d = descend(tester, Test::Target, *incumbent.best, descentOrders(network).front(), 0, grace);
    if (d.proven) out.proof = toProof(d);
    out.best = d.set.toKeySet();  // never larger than the incumbent
    out.size.lower_bound = std::min(*out.size.lower_bound, d.set.count());
  }
  result.summary.tested = tester.tested();
  result.summary.nodes = nodes;
  result.summary.cores = problem.cores.size();
  return result;
}

}  // namespace cedplan::search
