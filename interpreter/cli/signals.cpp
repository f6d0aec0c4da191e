// The stop signals: a flag set by the handler (lock-free, so safe in a handler), read by
// the command's loop.
#include "cli/signals.h"

#include <atomic>
#include <csignal>

namespace spbd::cli {

namespace {

std::atomic<int> signalled{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_command_stop_signal(int signal) { signalled = signal; }

}  // namespace

void stop_on_signals() {
  struct sigaction a = {};
  a.sa_handler = on_command_stop_signal;
  a.sa_flags = SA_RESETHAND;  // a second one ends the process
  sigemptyset(&a.sa_mask);
  sigaction(SIGINT, &a, nullptr);
  sigaction(SIGTERM, &a, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

int stop_signal() { return signalled.load(); }

}  // namespace spbd::cli
