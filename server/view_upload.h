#pragma once
// Classify / Teach with `views`: the first cloud and the request's further views of the same
// object, decoded under the daemon's limits and fused by core::FuseViews. Errors name the view
// ("view 2: ...") so a client knows which upload to fix; all views together stay within
// limits.max_points.
#include <google/protobuf/repeated_field.h>

#include <vector>

#include "affordance/v1/affordance.pb.h"
#include "config/daemon_config.h"
#include "core/cloud.h"
#include "core/fusion/view_fusion.h"
#include "core/status.h"

namespace affordance::server {

struct FusedUpload {
  core::Cloud cloud;  // unorganized, in the first view's frame
  std::vector<core::ViewAlignment> alignments;
  std::size_t input_points = 0;       // summed over the views, as decoded
  double decode_ms = 0, fuse_ms = 0;  // of the further views
};

core::StatusOr<FusedUpload> FuseUploadedViews(
    core::Cloud first, const google::protobuf::RepeatedPtrField<v1::Cloud>& views,
    const Limits& limits, const core::ViewFusionConfig& config);

void ToProto(const core::ViewAlignment& alignment, v1::ViewAlignment* out);

}  // namespace affordance::server
