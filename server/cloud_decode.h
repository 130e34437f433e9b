#pragma once
// Upload -> core::Cloud, enforcing the daemon's limits before anything large is allocated:
// ResourceExhausted beyond limits.max_cloud_bytes / max_points, InvalidArgument for a missing,
// empty or malformed cloud (file bytes are parsed by core::ReadCloud).
#include "affordance/v1/affordance.pb.h"
#include "config/daemon_config.h"
#include "core/cloud.h"
#include "core/status.h"

namespace affordance::server {

core::StatusOr<core::Cloud> DecodeCloud(const v1::Cloud& upload, const Limits& limits);

}  // namespace affordance::server
