// The daemon's own parts validate themselves here; ValidateDaemonConfig composes them with the
// core's (config/config_loader.h). Every message names the field by its key in the file.
#include "config/daemon_config.h"

#include <algorithm>
#include <set>
#include <string>

#include "config/config_loader.h"
#include "core/learning/learner_config_check.h"
#include "core/util/printable.h"

namespace affordance::server {
namespace {

core::Status Fail(const std::string& key, const std::string& why) {
  return core::InvalidArgument(key + ": " + why);
}

// HOST:PORT with both parts non-empty (or unix:PATH).
bool IsHostPort(const std::string& address) {
  const auto colon = address.rfind(':');
  return colon != std::string::npos && colon > 0 && colon + 1 < address.size();
}

}  // namespace

core::Status Limits::Validate() const {
  if (max_cloud_bytes < 1024 || max_cloud_bytes > (1u << 30))
    return Fail("limits.max_cloud_bytes", "must be within [1 KiB, 1 GiB]");
  if (max_points == 0) return Fail("limits.max_points", "must be positive");
  if (max_concurrent_requests < 1) return Fail("limits.max_concurrent_requests", "must be >= 1");
  if (max_labels < 1) return Fail("limits.max_labels", "must be >= 1");
  if (max_label_length < 1) return Fail("limits.max_label_length", "must be >= 1");
  if (shutdown_grace_s < 0) return Fail("limits.shutdown_grace_s", "must be >= 0");
  if (max_concurrent_per_peer < 0)
    return Fail("limits.max_concurrent_per_peer", "must be >= 0 (0 = no per-peer limit)");
  if (max_connections < 0)
    return Fail("limits.max_connections", "must be >= 0 (0 = from the descriptor limit)");
  if (connection_silent_timeout_ms < 100)
    return Fail("limits.connection_silent_timeout_ms", "must be >= 100");
  if (connection_idle_ms < 1000) return Fail("limits.connection_idle_ms", "must be >= 1000");
  return core::Status::Ok();
}

core::Status SecurityConfig::Validate() const {
  if (tls_cert_file.empty() != tls_key_file.empty())
    return Fail("security.tls_cert_file", "tls_cert_file and tls_key_file go together");
  static const std::set<std::string> kRights = {"read", "write", "capture"};
  for (const auto* rights : {&read_token_rights, &write_token_rights}) {
    for (const std::string& right : *rights) {
      if (!kRights.count(right)) {
        return Fail(rights == &read_token_rights ? "security.read_token_rights"
                                                 : "security.write_token_rights",
                    "expected read, write or capture, got '" + core::Printable(right, 32) + "'");
      }
    }
  }
  const auto grants = [](const std::vector<std::string>& rights, const char* right) {
    return std::find(rights.begin(), rights.end(), right) != rights.end();
  };
  if (!grants(read_token_rights, "read"))
    return Fail("security.read_token_rights", "must include read");
  if (!grants(write_token_rights, "read") || !grants(write_token_rights, "write"))
    return Fail("security.write_token_rights", "must include read and write");
  if (!tls_client_ca_file.empty() && tls_cert_file.empty())
    return Fail("security.tls_client_ca_file", "mutual TLS needs tls_cert_file and tls_key_file");
  return core::Status::Ok();
}

core::Status MetricsConfig::Validate() const {
  if (!listen.empty() && !IsHostPort(listen))
    return Fail("metrics.listen", "expected HOST:PORT or empty, got '" + listen + "'");
  return core::Status::Ok();
}

core::Status CaptureConfig::Validate() const {
  if (device_index < 0) return Fail("capture.device_index", "must be >= 0");
  if (max_frames < 1) return Fail("capture.max_frames", "must be >= 1");
  if (frames < 1 || frames > max_frames)
    return Fail("capture.frames", "must be within [1, max_frames]");
  if (frame_timeout_ms < 1) return Fail("capture.frame_timeout_ms", "must be >= 1");
  if (max_wait_ms < 0) return Fail("capture.max_wait_ms", "must be >= 0");
  if (!(min_valid_fraction > 0) || min_valid_fraction > 1)
    return Fail("capture.min_valid_fraction", "must be within (0, 1]");
  if (!(intrinsics.fx > 0) || !(intrinsics.fy > 0))
    return Fail("capture.intrinsics", "focal lengths must be positive");
  return core::Status::Ok();
}

core::Status ReviewConfig::Validate() const {
  if (max_entries < 1 || max_entries > 10000) return Fail("review.max_entries", "must be 1..10000");
  if (max_bytes < 1024) return Fail("review.max_bytes", "must be at least 1024");
  if (!(confidence_below >= 0 && confidence_below <= 1))
    return Fail("review.confidence_below", "must be within [0, 1]");
  return core::Status::Ok();
}

}  // namespace affordance::server

namespace affordance::config {

core::Status ValidateDaemonConfig(const server::DaemonConfig& c) {
  using server::Fail;
  if (c.listen.empty() || c.listen.rfind(':') == std::string::npos ||
      c.listen.rfind(':') + 1 >= c.listen.size()) {
    return Fail("listen", "expected HOST:PORT (or unix:PATH), got '" + c.listen + "'");
  }
  if (c.store_path.empty()) return Fail("store", "must not be empty");
  if (c.server_threads < 2) return Fail("server_threads", "must be at least 2");
  static const std::set<std::string> kLevels = {"trace", "debug",    "info", "warn",
                                                "error", "critical", "off"};
  if (!kLevels.count(c.log_level))
    return Fail("log_level", "expected trace|debug|info|warn|error|critical|off");
  AFF_RETURN_IF_ERROR(c.limits.Validate());
  AFF_RETURN_IF_ERROR(c.security.Validate());
  AFF_RETURN_IF_ERROR(c.metrics.Validate());
  AFF_RETURN_IF_ERROR(c.pipeline.Validate());
  AFF_RETURN_IF_ERROR(core::ValidateLearnerConfig(c.learner));
  AFF_RETURN_IF_ERROR(c.fusion.Validate());
  AFF_RETURN_IF_ERROR(c.scene.Validate());
  AFF_RETURN_IF_ERROR(c.open_set.Validate());
  AFF_RETURN_IF_ERROR(c.review.Validate());
  return c.capture.Validate();
}

}  // namespace affordance::config
