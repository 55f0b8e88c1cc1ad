#include "interrupt.hpp"

#include <atomic>

namespace cedplan::cli {

namespace {

// The one piece of global state in cedplan: a signal handler can reach nothing else. Written
// by the handler (lock-free atomics are async-signal-safe), read by the progress observers of
// any thread. 0 = no signal, else the signal's number.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

// Keeps the first signal's number (a SIGTERM after a Ctrl-C does not change the exit code).
extern "C" void onStopSignal(int signo) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signo);
}

}  // namespace

InterruptScope::InterruptScope() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: the handler runs once, then the default action is back (a second Ctrl-C
  // kills). SA_RESTART: a write to the output in progress is not cut by EINTR.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

bool interruptRequested() { return g_signal.load() != 0; }

int interruptExitCode() {
  const int signo = g_signal.load();
  return 128 + (signo != 0 ? signo : SIGINT);
}

}  // namespace cedplan::cli
