#include "analysis/search_context.hpp"

#include <limits>

#include "cedplan/analysis/placement.hpp"

namespace cedplan::search {

namespace {
// Report the number of sets tested once per this many tests (a test costs microseconds).
constexpr std::uint64_t kProgressStride = 32;
}  // namespace

WorkerPool::WorkerPool(std::size_t threads) {
  for (std::size_t w = 1; w < std::max<std::size_t>(threads, 1); ++w)
    threads_.emplace_back([this, w] { loop(w); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
}  // jthreads join here

void WorkerPool::drain(std::size_t worker) {
  for (;;) {
    const std::size_t i = next_.fetch_add(1);
    if (i >= count_) return;
    try {
      (*task_)(i, worker);
    } catch (...) {
      const std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void WorkerPool::loop(std::size_t worker) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    drain(worker);
    {
      const std::lock_guard lock(mutex_);
      if (--active_ == 0) done_.notify_one();
    }
  }
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t, std::size_t)>& task) {
  if (count == 0) return;
  if (threads_.empty() || count == 1) {
    for (std::size_t i = 0; i < count; ++i) task(i, 0);
    return;
  }
  {
    const std::lock_guard lock(mutex_);
    task_ = &task;
    count_ = count;
    next_.store(0);
    active_ = threads_.size();
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  drain(0);
  std::exception_ptr error;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return active_ == 0; });
    task_ = nullptr;
    error = error_;
  }
  if (error) std::rethrow_exception(error);
}

double wallClockLimit(const SearchOptions& options) {
  if (options.time_limit_s) return *options.time_limit_s;
  return options.work_limit ? std::numeric_limits<double>::infinity() : options.default_time_limit_s;
}

BoundMethod relaxationOf(BoundMethod method) {
  return method == BoundMethod::Faithful ? BoundMethod::Tightened : method;
}

bool mustHitCycles(BoundMethod method) {
  return method == BoundMethod::Faithful || method == BoundMethod::Tightened;
}

bool isDeployable(const Network& network, const KeyLineSet& key) {
  for (const LineIndex l : key.lines())
    if (deployOptions(network, key, l, PlacementPolicy::Auto).empty()) return false;
  return true;
}

SetTester::SetTester(const Network& network, const SearchOptions& options, WorkerPool& pool)
    : network_(network),
      capacity_rows_(options.capacity_rows),
      method_(options.method),
      relaxation_(relaxationOf(options.method)),
      deployable_(options.deployable),
      target_is_relaxation_(relaxation_ == method_ && !options.deployable),
      cycles_(mustHitCycles(options.method)),
      pool_(pool),
      workspaces_(pool.size()),
      progress_(options.progress) {}

bool SetTester::run(const LineBits& set, BoundMethod method, std::size_t worker) {
  const std::uint64_t tested = tested_.fetch_add(1) + 1;
  if (tested % kProgressStride == 0) progress_.advance(ProgressStage::Search, tested, 0);
  return isConstraintSatisficing(network_, set.toKeySet(), BoundOptions{method, capacity_rows_}, workspaces_[worker]);
}

bool SetTester::target(const LineBits& set, std::size_t worker) {
  if (deployable_ && !isDeployable(network_, set.toKeySet())) return false;
  return run(set, method_, worker);
}

bool SetTester::relaxed(const LineBits& set, std::size_t worker) { return run(set, relaxation_, worker); }

std::vector<char> SetTester::targetBatch(const std::vector<LineBits>& sets) {
  std::vector<char> out(sets.size(), 0);
  pool_.run(sets.size(), [&](std::size_t i, std::size_t w) { out[i] = target(sets[i], w) ? 1 : 0; });
  return out;
}

std::vector<char> SetTester::relaxedBatch(const std::vector<LineBits>& sets) {
  std::vector<char> out(sets.size(), 0);
  pool_.run(sets.size(), [&](std::size_t i, std::size_t w) { out[i] = relaxed(sets[i], w) ? 1 : 0; });
  return out;
}

}  // namespace cedplan::search
