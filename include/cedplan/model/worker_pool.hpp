#pragma once
// The one thread pool of the library and the CLI (key line searches, batch designs): a fixed
// set of threads; the caller is worker 0 and takes part in every batch. Tasks are indexed and
// write their results by index, so results never depend on the thread count.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace cedplan {

// The system refused a thread (a process limit, no memory for its stack): the pool is not made.
// The message says how many were asked for and the system's reason; a problem of the request
// (too many -j / --threads for this machine or its limits), not of the computation.
class ThreadStartError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class WorkerPool {
 public:
  // threads >= 1 (0 is read as 1). Throws ThreadStartError, after joining the threads started.
  explicit WorkerPool(std::size_t threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  [[nodiscard]] std::size_t size() const { return threads_.size() + 1; }
  // task(i, worker) for every i in [0, count), indices handed out in increasing order; returns
  // when all ran; rethrows the first exception a task threw.
  void run(std::size_t count, const std::function<void(std::size_t, std::size_t)>& task);
  // True while run() hands tasks to more than one worker.
  [[nodiscard]] bool busy() const { return busy_.load(); }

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
  std::atomic<bool> busy_{false};
  std::size_t generation_ = 0;
  std::size_t active_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace cedplan
