#include "cedplan/model/worker_pool.hpp"

#include <algorithm>
#include <string>

namespace cedplan {

WorkerPool::WorkerPool(std::size_t threads) {
  const std::size_t wanted = std::max<std::size_t>(threads, 1);
  try {
    threads_.reserve(wanted - 1);
    for (std::size_t w = 1; w < wanted; ++w) threads_.emplace_back([this, w] { loop(w); });
  } catch (const std::exception& e) {  // std::system_error from the thread, or bad_alloc
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;  // the threads started return, so that threads_ can join them
    }
    wake_.notify_all();
    throw ThreadStartError("cannot start " + std::to_string(wanted) + " threads (" + std::to_string(threads_.size() + 1) +
                           " started): " + e.what());
  }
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
  busy_.store(true);
  wake_.notify_all();
  drain(0);
  std::exception_ptr error;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return active_ == 0; });
    task_ = nullptr;
    error = error_;
  }
  busy_.store(false);
  if (error) std::rethrow_exception(error);
}

}  // namespace cedplan
