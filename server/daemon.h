#pragma once
// affordanced's life (a Daemon object in daemon.cc, one method a stage): read tokens and TLS
// material, open the store, start the gRPC server (health NOT_SERVING) and the metrics endpoint,
// load the knowledge base, seed it if empty, SERVING and sd_notify READY=1 (plus a progress-gated
// watchdog when systemd asks for one). SIGHUP re-reads the token files. On SIGTERM/SIGINT:
// STOPPING=1, NOT_SERVING, refuse new calls, let in-flight calls finish within the grace period,
// shut down, close the store.
#include "config/daemon_config.h"

namespace affordance::server {

// Blocks until a termination signal; returns the process exit code (0 after a clean shutdown,
// 1 when start-up fails). SIGTERM, SIGINT and SIGHUP must already be blocked in every thread
// (BlockTerminationSignals, before any thread is created).
int RunDaemon(const DaemonConfig& config);
void BlockTerminationSignals();
// The gRPC thread cap: server_threads, but at least max_concurrent_requests + 16, so that calls
// beyond the admission limit are refused by the daemon and health always finds a thread.
int EffectiveServerThreads(const DaemonConfig& config);
// Raises the soft descriptor limit to the hard one; returns the limit now in force.
int RaiseDescriptorLimit();

}  // namespace affordance::server
