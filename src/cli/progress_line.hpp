#pragma once
// The progress line of long work on stderr, e.g. `verify: 12/61 scenarios  19% ETA 0:42`, redrawn
// in place (carriage return) at most kRedrawsPerSecond times a second and erased when the work
// ends, so what follows on stderr (run's summary) starts on a clean line. Drawn only when stderr
// is a terminal and --quiet was not given; otherwise it writes nothing at all. Its stop request
// is the interrupt flag (interrupt.hpp).
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "cedplan/model/progress.hpp"

namespace cedplan::cli {

// A progress line is wanted: stderr is a terminal and the user did not ask for --quiet.
[[nodiscard]] bool progressWanted(bool quiet);

class ProgressLine final : public ProgressObserver {
 public:
  explicit ProgressLine(bool enabled);  // ProgressLine(progressWanted(quiet))
  ~ProgressLine() override;             // finish()
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  void advance(ProgressStage stage, std::uint64_t done, std::uint64_t total) override;
  [[nodiscard]] bool stopRequested() const override;
  // Erase the line (if one is drawn); a later advance draws again.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  void draw(const std::string& text);

  const bool enabled_;
  std::mutex mutex_;
  std::optional<ProgressStage> stage_;
  std::uint64_t last_done_ = 0;
  Clock::time_point stage_start_;
  Clock::time_point last_draw_;
  std::size_t drawn_width_ = 0;  // characters on the line now (0 = nothing drawn)
};

}  // namespace cedplan::cli
