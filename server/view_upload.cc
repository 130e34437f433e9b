#include "server/view_upload.h"

#include <chrono>
#include <string>

#include "server/cloud_decode.h"

namespace affordance::server {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

core::StatusOr<FusedUpload> FuseUploadedViews(
    core::Cloud first, const google::protobuf::RepeatedPtrField<v1::Cloud>& views,
    const Limits& limits, const core::ViewFusionConfig& config) {
  const std::size_t count = 1 + static_cast<std::size_t>(views.size());
  if (count > config.max_views) {
    return core::InvalidArgument(std::to_string(count) + " views exceed fusion.max_views (" +
                                 std::to_string(config.max_views) + ")");
  }
  FusedUpload upload;
  const auto decode_start = Clock::now();
  std::vector<core::Points> points;
  points.reserve(count);
  upload.input_points = first.size();
  points.push_back(std::move(first.points));
  for (int i = 0; i < views.size(); ++i) {
    core::StatusOr<core::Cloud> view = DecodeCloud(views[i], limits);
    const std::string name = "view " + std::to_string(i + 2) + ": ";
    if (!view.ok()) return core::Status(view.status().code(), name + view.status().message());
    upload.input_points += view->size();
    if (upload.input_points > limits.max_points) {
      return core::ResourceExhausted("the views hold " + std::to_string(upload.input_points) +
                                     " points together, above limits.max_points (" +
                                     std::to_string(limits.max_points) + ")");
    }
    points.push_back(std::move(view->points));
  }
  upload.decode_ms = MsSince(decode_start);
  const auto fuse_start = Clock::now();
  core::StatusOr<core::FusedViews> fused = core::FuseViews(points, config);
  if (!fused.ok()) return fused.status();
  upload.fuse_ms = MsSince(fuse_start);
  upload.cloud.points = std::move(fused->points);
  upload.cloud.width = static_cast<std::uint32_t>(upload.cloud.points.size());
  upload.cloud.height = 1;
  upload.alignments = std::move(fused->alignments);
  return upload;
}

void ToProto(const core::ViewAlignment& alignment, v1::ViewAlignment* out) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out->add_transform(alignment.T_reference_view(r, c));
  out->set_overlap(alignment.overlap);
  out->set_rms_m(alignment.rms_m);
}

}  // namespace affordance::server
