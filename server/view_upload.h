#pragma once
// Classify / Teach with `views`: the request's further views of the same object, decoded under
// the daemon's limits (the engine fuses them). Errors name the view ("view 2: ...") so a client
// knows which upload to fix; all views together, the first included, stay within
// limits.max_points.
#include <google/protobuf/repeated_field.h>

#include <cstddef>
#include <vector>

#include "affordance/v1/affordance.pb.h"
#include "config/daemon_config.h"
#include "core/cloud.h"
#include "core/status.h"

namespace affordance::server {

core::StatusOr<std::vector<core::Cloud>> DecodeViews(
    const google::protobuf::RepeatedPtrField<v1::Cloud>& views, std::size_t first_points,
    const Limits& limits);

}  // namespace affordance::server
