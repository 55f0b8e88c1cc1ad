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

namespace cedplan::search {

// The time limit, the work budget (SearchOptions::work_limit) and the caller's stop request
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
    return interrupted() || overBudget(own_work) || elapsed() > limit_s_;
  }
  [[nodiscard]] bool interrupted() const { return progress_.stopRequested(); }
  // Why passed() said so, for the result note (after a settle covering all work done).
  [[nodiscard]] const char* stopReason() const {
    if (interrupted()) return "an interrupt";
    return overBudget() ? "the work budget" : "the time limit";
  }

 private:
  double limit_s_;
  std::optional<std::uint64_t> work_limit_;
  std::uint64_t settled_ = 0;
  Progress progress_;
  std::chrono::steady_clock::time_point start_;
};

// The wall-clock limit of a scalable search: --time-limit, else none with a work budget (the
// budget alone bounds the search, reproducibly), else options.default_time_limit_s.
[[nodiscard]] double wallClockLimit(const SearchOptions& options);

// Fixed pool of threads; the caller is worker 0 and takes part in every batch. Tasks are
// indexed and write their results by index, so results never depend on the thread count.
class WorkerPool {
 public:
  explicit WorkerPool(std::size_t threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  [[nodiscard]] std::size_t size() const { return threads_.size() + 1; }
  // task(i, worker) for every i in [0, count); returns when all ran; rethrows a task's exception.
  void run(std::size_t count, const std::function<void(std::size_t, std::size_t)>& task);

 private:
  void drain(std::size_t worker);
  void loop(std::size_t worker);

  std::vector<std::jthread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t, std::size_t)>* task_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};
  std::size_t generation_ = 0;
  std::size_t active_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

// The monotone relaxation Q of a method (see the file comment).
[[nodiscard]] BoundMethod relaxationOf(BoundMethod method);
// Faithful and tightened fail on every key-free cycle (Lemma 5.1; flow_bounds.hpp), so their
// satisficing sets hit every cycle. lp bounds key-free cycles through the capacity rows.
[[nodiscard]] bool mustHitCycles(BoundMethod method);
// Every key line has a Definition 6.6 deployment under PlacementPolicy::Auto. The options of
// different lines never compete for a bus (a CED bus is incident to no other key line, and a
// droop end may serve several lines), so this is also a joint assignment.
[[nodiscard]] bool isDeployable(const Network& network, const KeyLineSet& key);

class SetTester {
 public:
  SetTester(const Network& network, const SearchOptions& options, WorkerPool& pool);

  [[nodiscard]] const Network& network() const { return network_; }
  [[nodiscard]] std::size_t numLines() const { return network_.numLines(); }
  [[nodiscard]] WorkerPool& pool() { return pool_; }
  [[nodiscard]] bool targetIsRelaxation() const { return target_is_relaxation_; }
  [[nodiscard]] bool cyclesMustBeHit() const { return cycles_; }
  [[nodiscard]] std::uint64_t tested() const { return tested_.load(); }

  // P and Q on one set, run by `worker` with that worker's workspace.
  [[nodiscard]] bool target(const LineBits& set, std::size_t worker);
  [[nodiscard]] bool relaxed(const LineBits& set, std::size_t worker);
  // Batches over the pool; result i is the verdict on sets[i].
  [[nodiscard]] std::vector<char> targetBatch(const std::vector<LineBits>& sets);
  [[nodiscard]] std::vector<char> relaxedBatch(const std::vector<LineBits>& sets);

 private:
  [[nodiscard]] bool run(const LineBits& set, BoundMethod method, std::size_t worker);

  const Network& network_;
  bool capacity_rows_ = true;
  BoundMethod method_;
  BoundMethod relaxation_;
  bool deployable_;
  bool target_is_relaxation_;
  bool cycles_;
  WorkerPool& pool_;
  std::vector<BoundsWorkspace> workspaces_;  // one per worker
  std::atomic<std::uint64_t> tested_{0};
  Progress progress_;  // told every kProgressStride tests
};

}  // namespace cedplan::search
