#pragma once
// affordanced's life: open the store, start the gRPC server (health NOT_SERVING), load the
// knowledge base, seed it if empty, SERVING; on SIGTERM/SIGINT: NOT_SERVING, refuse new calls,
// Shutdown with a grace deadline, close the store.
#include "config/daemon_config.h"

namespace affordance::server {

// Blocks until a termination signal; returns the process exit code (0 after a clean shutdown,
// 1 when start-up fails). SIGTERM and SIGINT must already be blocked in every thread
// (BlockTerminationSignals, before any thread is created).
int RunDaemon(const DaemonConfig& config);
void BlockTerminationSignals();

}  // namespace affordance::server
