#include "server/request_clouds.h"

#include <string>

#include "server/cloud_decode.h"

namespace affordance::server {

RequestClouds::RequestClouds(const DaemonConfig& config, FrameSourceFactory frame_source)
    : limits_(config.limits),
      camera_(config.capture,
              frame_source ? std::move(frame_source) : FreenectSourceFactory(config.capture)) {}

core::StatusOr<core::Cloud> RequestClouds::Acquire(v1::CloudSource source, const v1::Cloud& upload,
                                                   const v1::KinectOptions& kinect,
                                                   std::chrono::system_clock::time_point deadline,
                                                   const core::CancelFn& cancelled,
                                                   double* capture_ms, CapturedCloud* captured) {
  *capture_ms = 0;
  if (source == v1::CLOUD_SOURCE_UPLOAD) return DecodeCloud(upload, limits_);
  if (source != v1::CLOUD_SOURCE_KINECT) {
    return core::InvalidArgument("unknown cloud source " + std::to_string(source));
  }
  AFF_ASSIGN_OR_RETURN(
      CapturedCloud frame,
      camera_.Capture(kinect.frames(), kinect.frame_timeout_ms(), deadline, cancelled));
  *capture_ms = frame.capture_ms;
  core::Cloud cloud = std::move(frame.cloud);
  if (captured != nullptr) *captured = std::move(frame);  // without its cloud
  return cloud;
}

}  // namespace affordance::server
