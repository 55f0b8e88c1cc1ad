#pragma once
// Progress of long work (key line search, rating, verification of many scenarios, batch) and a
// cooperative stop request. The library reports how far it is and asks, at points where it can
// stop with a consistent partial result, whether it should; it never reads a terminal or a signal
// itself. Options structs hold a `Progress`; the default one reports nothing and never stops, so
// callers that do not care are unchanged.
#include "cedplan/model/enum_names.hpp"
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>

namespace cedplan {

enum class ProgressStage {
  Search,        // key line sets tested (Procedure 5.2 and the scalable searches)
  Rating,        // worst-case duty bounds of the design alternatives (key set, placement, epsilon)
  Verification,  // scenarios simulated under CED and plain droop (SPEC §9)
  Batch,         // network files designed
  Audit,         // contingencies (lines out) audited
};

template <>
struct EnumNames<ProgressStage> {
  static constexpr std::array<EnumName<ProgressStage>, 5> entries{{{ProgressStage::Search, "search"}, {ProgressStage::Rating, "rating"}, {ProgressStage::Verification, "verify"}, {ProgressStage::Batch, "batch"}, {ProgressStage::Audit, "audit"}}};
};

// Why work stopped early, if it did.
enum class StopCause { None, TimeLimit, Interrupted };
template <>
struct EnumNames<StopCause> {
  static constexpr std::array<EnumName<StopCause>, 3> entries{{{StopCause::None, "none"}, {StopCause::TimeLimit, "time_limit"}, {StopCause::Interrupted, "interrupted"}}};
};

// Implemented by whoever shows progress (the CLI's terminal line, a test). Both functions may be
// called from any thread of a search's worker pool, concurrently: implementations must be
// thread-safe and cheap (a search calls advance every few dozen tests).
class ProgressObserver {
 public:
  virtual ~ProgressObserver() = default;
  // `done` units of `stage` so far, of `total` (0: the total is not known in advance).
  virtual void advance(ProgressStage stage, std::uint64_t done, std::uint64_t total) = 0;
  // True once the work should stop, and from then on; the library then ends like at a time
  // limit, with the partial result marked as interrupted.
  [[nodiscard]] virtual bool stopRequested() const = 0;
};

// A handle on an observer, or on none, and optionally a wall-clock deadline (the --time-limit of
// a whole command: docs/reliability.md). Copyable; does not own the observer, which must outlive
// the work it watches. stopRequested() is true once the observer asks to stop or the deadline has
// passed; the two causes are told apart by interruptRequested() / deadlinePassed().
class Progress {
 public:
  using Clock = std::chrono::steady_clock;

  Progress() = default;  // reports nothing, never stops
  explicit Progress(ProgressObserver& observer) : observer_(&observer) {}

  // The same observer, stopping also at `deadline` (the earlier one if this already has one).
  [[nodiscard]] Progress withDeadline(Clock::time_point deadline) const {
    Progress p = *this;
    p.deadline_ = deadline_ ? std::min(*deadline_, deadline) : deadline;
    return p;
  }
  // The same, `seconds` from now.
  [[nodiscard]] Progress withTimeLimit(double seconds) const {
    return withDeadline(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
  }

  void advance(ProgressStage stage, std::uint64_t done, std::uint64_t total) const {
    if (observer_ != nullptr) observer_->advance(stage, done, total);
  }
  [[nodiscard]] bool interruptRequested() const { return observer_ != nullptr && observer_->stopRequested(); }
  [[nodiscard]] bool deadlinePassed() const { return deadline_ && Clock::now() >= *deadline_; }
  [[nodiscard]] bool stopRequested() const { return interruptRequested() || deadlinePassed(); }
  [[nodiscard]] std::optional<Clock::time_point> deadline() const { return deadline_; }
  // Why stopRequested() is true now (an interrupt wins over the deadline).
  [[nodiscard]] StopCause stopCause() const {
    return interruptRequested() ? StopCause::Interrupted : deadlinePassed() ? StopCause::TimeLimit : StopCause::None;
  }

 private:
  ProgressObserver* observer_ = nullptr;
  std::optional<Clock::time_point> deadline_;
};

}  // namespace cedplan
