// Async-signal-safe stop request: the handler only stores the signal and restores the default
// action, so a second Ctrl-C still kills a run that does not stop.
#include "host/run/interrupt.h"

#include <atomic>
#include <csignal>

namespace gazeflow {
namespace {

std::atomic<int> g_signal{0};

extern "C" void on_stop_signal(int signo) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signo);
  std::signal(signo, SIG_DFL);
}

}  // namespace

void install_interrupt_handlers() {
  static const bool installed = [] {
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    std::signal(SIGXFSZ, SIG_IGN);
    return true;
  }();
  (void)installed;
}

int interrupt_signal() { return g_signal.load(std::memory_order_relaxed); }

const char* interrupt_signal_name(int signo) {
  switch (signo) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "signal";
  }
}

}  // namespace gazeflow
