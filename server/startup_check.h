#pragma once
// Everything affordanced verifies before it binds a port, and exactly what `--check-config`
// runs, so that a configuration the check accepts also starts: the configuration's range checks
// (config::ValidateDaemonConfig), the token files (LoadTokens) and TLS material
// (MakeServerCredentials), the knowledge base's location, and the seed manifest (parsed as the
// daemon parses it, every cloud it names read by core::ReadCloudFile with the upload limits).
#include "config/daemon_config.h"
#include "core/status.h"

namespace affordance::server {

// `credentials_dir`: systemd's $CREDENTIALS_DIRECTORY or null. The message names the key at
// fault and the resolved path ("seed_manifest: cannot read /etc/x/manifest.csv ...").
core::Status CheckStartup(const DaemonConfig& config, const char* credentials_dir);

}  // namespace affordance::server
