#pragma once
// Private: what the scalable key-line searches share — a deadline, a small worker pool, and
// the two tests a search runs on candidate sets:
//  - the target test P: Theorem 5.1 with the chosen method (and, with --deployable, every key
//    line has a Definition 6.6 deployment);
//  - its monotone relaxation Q, with P(S) => Q(S) for every S: the method itself when it is
//    monotone (tightened, lp, SPEC §5), tightened for faithful (tightened half-edge values are
//    never above the faithful ones, src/analysis/half_edge_bounds.hpp, so a set that passes
//    faithful passes tightened).
// Q is what all pruning uses: a set failing Q fails P, and so does each of its subsets.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "analysis/search_bits.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/model/worker_pool.hpp"

namespace cedplan::search {

// The time limit, the work budget (SearchOptions::search_budget) and the caller's stop request
// (SearchOptions::progress), which end a search the same way. Work is counted in Theorem 5.1
// tests plus hitting-set branch-and-bound nodes. So that a budget stop does not depend on the
// thread count, the work done so far is recorded (settle) only by the sequential code between
// batches; a task running in a batch adds the work it did itself (its own descent, its own
// branch and bound) and never reads what the other tasks did.
class Deadline {
 public:
  Deadline(double limit_s, std::optional<std::uint64_t> work_limit, const Progress& progress = {})
      : limit_s_(limit_s), work_limit_(work_limit), progress_(progress), start_(std::chrono::steady_clock::now()) {}
  [[nodiscard]] double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  // Sequential code only, never while a batch runs.
  void settle(std::uint64_t work_so_far) { settled_ = work_so_far; }
  // `own_work`: work the caller did since the last settle (deterministic for that caller).
  [[nodiscard]] bool overBudget(std::uint64_t own_work = 0) const {
    return work_limit_ && settled_ + own_work >= *work_limit_;
  }
  [[nodiscard]] bool passed(std::uint64_t own_work = 0) const {
    return progress_.stopRequested() || overBudget(own_work) || elapsed() > limit_s_;
  }
  [[nodiscard]] bool interrupted() const { return progress_.interruptRequested(); }
  // Why passed() said so (after a settle covering all work done).
  [[nodiscard]] SearchStop stopReason() const {
    if (interrupted()) return SearchStop::Interrupted;
    return overBudget() ? SearchStop::WorkBudget : SearchStop::TimeLimit;
  }

 private:
  double limit_s_;
  std::optional<std::uint64_t> work_limit_;
  std::uint64_t settled_ = 0;
  Progress progress_;
  std::chrono::steady_clock::time_point start_;
};

// The final irreducibility proof of the best set may overrun the time limit and the work budget
// by this share of them (a descent is two rounds of |set| tests).
constexpr double kProofGraceShare = 0.1;

// The wall-clock limit of a scalable search: --time-limit, else none with a work budget (the
// budget alone bounds the search, reproducibly), else options.default_time_limit.
[[nodiscard]] double wallClockLimit(const SearchOptions& options);

// The monotone relaxation Q of a method (see the file comment).
[[nodiscard]] BoundMethod relaxationOf(BoundMethod method);
// Faithful and tightened fail on every key-free cycle (Lemma 5.1; flow_bounds.hpp), so their
// satisficing sets hit every cycle. lp bounds key-free cycles through the capacity rows.
[[nodiscard]] bool mustHitCycles(BoundMethod method);
// Every key line has a Definition 6.6 deployment under PlacementPolicy::Auto. The options of
// different lines never compete for a bus (a CED bus is incident to no other key line, and a
// droop end may serve several lines), so this is also a joint assignment.
[[nodiscard]] bool isDeployable(const Network& network, const KeyLineSet& key);
// The lines some key set deploys: those with a deployment as the only key line. A larger key set
// only raises key degrees (canBeCed needs degree 1), so a line not placeable alone is placeable
// in no set: every deployable key set lies within these lines.
[[nodiscard]] LineBits placeableLines(const Network& network);
// The lines among `candidates` that no key set containing `base` deploys: those without a
// deployment in base + {l}. Key degrees only grow with the set (canBeCed needs degree 1), so
// every superset fails them too. With base = the forced lines: lines no satisficing set deploys.
[[nodiscard]] LineBits undeployableBeside(const Network& network, const LineBits& base, const LineBits& candidates);

class SetTester {
 public:
  SetTester(const Network& network, const SearchOptions& options, WorkerPool& pool);

  [[nodiscard]] const Network& network() const { return network_; }
  [[nodiscard]] std::size_t numLines() const { return network_.numLines(); }
  [[nodiscard]] WorkerPool& pool() { return pool_; }
  [[nodiscard]] bool targetIsRelaxation() const { return target_is_relaxation_; }
  [[nodiscard]] bool cyclesMustBeHit() const { return cycles_; }
  [[nodiscard]] std::uint64_t tested() const { return tested_.load(); }
  // True once a test was cut short by the time limit or an interrupt (kvl tests take seconds):
  // its false meant nothing, so from then on no false may be used as a proof.
  [[nodiscard]] bool aborted() const { return aborted_.load(); }

  // P and Q on one set, run by `worker` with that worker's evaluators.
  [[nodiscard]] bool target(const LineBits& set, std::size_t worker);
  [[nodiscard]] bool relaxed(const LineBits& set, std::size_t worker);
  // The lines outside `set` whose bounds exceed pmax under Q with `set` keyed (one test), for a
  // bottom-up start; empty when Q passes or gives no per-line answer (an empty relaxation).
  [[nodiscard]] LineBits failingLines(const LineBits& set, std::size_t worker);
  // The lines not known forced that can be forced (in every satisficing set): for lp and kvl
  // those beyond pmax with the known forced lines keyed (a line's bound only falls as others are
  // keyed, so a line within pmax there is within in E minus itself), every line otherwise. One
  // test, the first call only; call it outside a batch.
  [[nodiscard]] const LineBits& forcedCandidates();
  [[nodiscard]] bool perLineMonotone() const { return per_line_monotone_; }
  // SearchOptions::known_forced.
  [[nodiscard]] const LineBits& knownForced() const { return known_forced_; }
  // Batches over the pool; result i is the verdict on sets[i].
  [[nodiscard]] std::vector<char> targetBatch(const std::vector<LineBits>& sets);
  [[nodiscard]] std::vector<char> relaxedBatch(const std::vector<LineBits>& sets);

 private:
  [[nodiscard]] bool count();
  bool verdict(FlowBoundEvaluator& evaluator, const LineBits& set);
  // The evaluator `worker` tests with: outside a batch, worker 0 has every thread of the bound
  // options (the kvl blocks in parallel), inside one a single thread.
  FlowBoundEvaluator& evaluator(std::vector<FlowBoundEvaluator>& of, std::size_t worker);

  const Network& network_;
  bool deployable_;
  bool target_is_relaxation_;
  bool cycles_;
  WorkerPool& pool_;
  // Per worker: the target test's evaluator and, when Q differs from P's method, Q's.
  std::vector<FlowBoundEvaluator> target_;
  std::vector<FlowBoundEvaluator> relaxed_;
  std::atomic<std::uint64_t> tested_{0};
  std::atomic<bool> aborted_{false};
  Progress progress_;  // told every kProgressStride tests
  std::size_t bound_threads_;  // the bound options' threads, for tests outside a batch
  bool per_line_monotone_;     // Q is lp or kvl
  std::optional<LineBits> forced_candidates_;
  LineBits known_forced_;
};

}  // namespace cedplan::search
