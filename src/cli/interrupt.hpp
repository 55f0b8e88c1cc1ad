#pragma once
// Ctrl-C (SIGINT) and SIGTERM during long work: the first one becomes a stop request that the
// library sees through ProgressObserver::stopRequested (progress_line.hpp), so the command ends
// with its partial result marked interrupted; the second one kills at once (default action).
// Only `run`, `search` and `batch` install the handlers; every other command dies on Ctrl-C as
// usual (their output is written atomically or not at all).
#include <signal.h>

namespace cedplan::cli {

// While alive, SIGINT and SIGTERM set the interrupt flag instead of killing; the handler is then
// reset to the default, so a second signal kills. The previous dispositions come back on
// destruction.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// A signal arrived while an InterruptScope was alive.
[[nodiscard]] bool interruptRequested();

// Exit code of a command that stopped on a signal: 128 + its number, the shell convention
// (130 for SIGINT, 143 for SIGTERM). Outside SPEC §11's table of 0-3 on purpose: scripts tell
// an interrupted run from a finished one the usual way.
[[nodiscard]] int interruptExitCode();

}  // namespace cedplan::cli
