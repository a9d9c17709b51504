#pragma once
// SIGINT / SIGTERM handling for processes: the handler only sets a flag; loops poll it.

namespace tether::common {

// Installs handlers for SIGINT and SIGTERM (idempotent).
void installShutdownHandlers();
// True once SIGINT or SIGTERM has arrived.
bool shutdownRequested();
// For tests and for processes that end themselves.
void requestShutdown();

}  // namespace tether::common
