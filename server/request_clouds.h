#pragma once
// The cloud a request names: an upload decoded under the daemon's limits
// (server/cloud_decode.h), or a capture from the Kinect (server/kinect_camera.h, whose error
// codes it passes through).
#include <chrono>

#include "affordance/v1/affordance.pb.h"
#include "config/daemon_config.h"
#include "core/cloud.h"
#include "core/status.h"
#include "server/kinect_camera.h"

namespace affordance::server {

class RequestClouds {
 public:
  RequestClouds(const DaemonConfig& config, FrameSourceFactory frame_source);

  // capture_ms: the Kinect's capture time (0 for uploads); `captured` (may be null) receives the
  // capture's details without its cloud. InvalidArgument for an unknown source.
  core::StatusOr<core::Cloud> Acquire(v1::CloudSource source, const v1::Cloud& upload,
                                      const v1::KinectOptions& kinect,
                                      std::chrono::system_clock::time_point deadline,
                                      const core::CancelFn& cancelled, double* capture_ms,
                                      CapturedCloud* captured = nullptr);

 private:
  const Limits limits_;
  KinectCamera camera_;  // its own mutex
};

}  // namespace affordance::server
