#include "progress_line.hpp"

#include <unistd.h>

#include <cstdio>

#include "interrupt.hpp"

namespace cedplan::cli {

namespace {

// People read a line redrawn 10 times a second; more only costs terminal output.
constexpr double kRedrawsPerSecond = 10.0;

const char* unitOf(ProgressStage stage) {
  switch (stage) {
    case ProgressStage::Search: return "sets tested";
    case ProgressStage::Rating: return "duty evaluations";
    case ProgressStage::Verification: return "scenarios";
    case ProgressStage::Batch: return "files";
    case ProgressStage::Audit: return "contingencies";
  }
  return "";
}

// m:ss, or h:mm:ss from an hour on.
std::string clockText(double seconds) {
  const auto s = static_cast<long long>(seconds + 0.5);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%lld:%02lld", s / 60, s % 60);
  return text;
}

// "verify: 12/61 scenarios  19% ETA 0:42" when the total is known (no ETA before the first unit),
// "search: 1234 sets tested  0:03" (elapsed) when it is not.
std::string progressText(ProgressStage stage, std::uint64_t done, std::uint64_t total, double elapsed_s) {
  std::string text = std::string(toString(stage)) + ": " + std::to_string(done);
  if (total == 0) return text + " " + unitOf(stage) + "  " + clockText(elapsed_s);
  text += "/" + std::to_string(total) + " " + unitOf(stage);
  text += "  " + std::to_string(done >= total ? 100 : done * 100 / total) + "%";
  if (done > 0 && done < total)
    text += " ETA " + clockText(elapsed_s * static_cast<double>(total - done) / static_cast<double>(done));
  return text;
}

}  // namespace

bool progressWanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

ProgressLine::ProgressLine(bool enabled) : enabled_(enabled) {}

ProgressLine::~ProgressLine() { finish(); }

bool ProgressLine::stopRequested() const { return interruptRequested(); }

void ProgressLine::advance(ProgressStage stage, std::uint64_t done, std::uint64_t total) {
  if (!enabled_) return;
  const std::lock_guard lock(mutex_);
  const Clock::time_point now = Clock::now();
  // A new stage, or a known-total count starting over, restarts the clock of the ETA. (Counts
  // of unknown total come from a search's worker threads, possibly a little out of order.)
  const bool restart = stage_ != stage || (total != 0 && done < last_done_);
  if (restart) {
    stage_ = stage;
    stage_start_ = now;
  }
  last_done_ = done;
  const bool last = total != 0 && done >= total;
  if (!restart && !last && std::chrono::duration<double>(now - last_draw_).count() < 1.0 / kRedrawsPerSecond)
    return;
  last_draw_ = now;
  draw(progressText(stage, done, total, std::chrono::duration<double>(now - stage_start_).count()));
}

void ProgressLine::finish() {
  if (!enabled_) return;
  const std::lock_guard lock(mutex_);
  if (drawn_width_ == 0) return;
  draw("");
  drawn_width_ = 0;
  stage_.reset();
  last_done_ = 0;
}

// Carriage return, the new text, and blanks over what is left of the previous one.
void ProgressLine::draw(const std::string& text) {
  std::string out = "\r" + text;
  if (drawn_width_ > text.size()) out += std::string(drawn_width_ - text.size(), ' ');
  if (text.empty()) out += "\r";
  drawn_width_ = text.size();
  std::size_t written = 0;
  while (written < out.size()) {
    const ssize_t n = ::write(STDERR_FILENO, out.data() + written, out.size() - written);
    if (n <= 0) return;  // a progress line is not worth failing for
    written += static_cast<std::size_t>(n);
  }
}

}  // namespace cedplan::cli
