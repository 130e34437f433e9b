#pragma once
// YAML -> DaemonConfig. Strict: unknown keys and wrongly typed values are errors whose message
// names the key path ("learner.similarity_config.icp.max_iterations: expected an integer").
// Keys that are absent keep the defaults of DaemonConfig / core's structs. Relative paths in a
// file (store, seed_manifest) are resolved against the file's directory.
#include <string>
#include <vector>

#include "config/daemon_config.h"
#include "core/status.h"

namespace affordance::config {

// Parses YAML text. `base_dir` resolves relative paths (empty: keep them as written).
core::StatusOr<server::DaemonConfig> ParseDaemonConfig(const std::string& yaml_text,
                                                       const std::string& base_dir = "");
// Reads and parses a file; NotFound when it cannot be read.
core::StatusOr<server::DaemonConfig> LoadDaemonConfigFile(const std::string& path);
// Range checks that need the whole config (positive limits, parsable listen address, ...).
core::Status ValidateDaemonConfig(const server::DaemonConfig& config);
// What is valid but unsafe (no authentication, or tokens in plaintext, on an address other
// machines reach): the daemon logs each at start-up, --check-config prints them.
std::vector<std::string> DaemonConfigWarnings(const server::DaemonConfig& config);
// True for an address only this machine reaches (127.x, localhost, [::1], unix:).
bool IsLoopbackAddress(const std::string& address);

}  // namespace affordance::config
