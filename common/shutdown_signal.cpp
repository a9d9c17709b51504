#include "common/shutdown_signal.h"

#include <csignal>

namespace tether::common {

namespace {
volatile std::sig_atomic_t g_shutdown = 0;
void onSignal(int) { g_shutdown = 1; }
}  // namespace

void installShutdownHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool shutdownRequested() { return g_shutdown != 0; }
void requestShutdown() { g_shutdown = 1; }

}  // namespace tether::common
