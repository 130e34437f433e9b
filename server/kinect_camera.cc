#include "server/kinect_camera.h"

#include <cmath>
#include <string>
#include <vector>

#include "capture/freenect_source.h"
#include "core/capture/depth_to_cloud.h"
#include "server/metrics.h"

namespace affordance::server {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMaxFrameTimeoutMs = 60000;

}  // namespace

FrameSourceFactory FreenectSourceFactory(const CaptureConfig& config) {
  capture::FreenectOptions options;
  options.device_index = config.device_index;
  options.with_rgb = config.with_rgb;
  options.intrinsics = config.intrinsics;
  return [options]() -> core::StatusOr<std::unique_ptr<core::FrameSource>> {
    AFF_ASSIGN_OR_RETURN(auto source, capture::FreenectSource::Open(options));
    return std::unique_ptr<core::FrameSource>(std::move(source));
  };
}

KinectCamera::KinectCamera(CaptureConfig config, FrameSourceFactory factory)
    : config_(std::move(config)), factory_(std::move(factory)) {}

KinectCamera::~KinectCamera() {
  if (source_) SetKinectConnected(false);
}

core::Status KinectCamera::Lock(std::chrono::system_clock::time_point deadline,
                                const core::CancelFn& cancelled) {
  const auto give_up = Clock::now() + std::chrono::milliseconds(config_.max_wait_ms);
  while (!mutex_.try_lock_for(std::chrono::milliseconds(20))) {
    if (cancelled && cancelled()) return core::Cancelled("gave up waiting for the Kinect");
    if (Clock::now() >= give_up || std::chrono::system_clock::now() >= deadline) {
      return core::ResourceExhausted("the Kinect is busy with another capture; retry later");
    }
  }
  return core::Status::Ok();
}

core::StatusOr<CapturedCloud> KinectCamera::Capture(int frames, int frame_timeout_ms,
                                                    std::chrono::system_clock::time_point deadline,
                                                    const core::CancelFn& cancelled) {
  if (frames == 0) frames = config_.frames;
  if (frame_timeout_ms == 0) frame_timeout_ms = config_.frame_timeout_ms;
  if (frames < 1 || frames > config_.max_frames) {
    return core::InvalidArgument("frames must be within [1, " + std::to_string(config_.max_frames) +
                                 "] (0 = configured)");
  }
  if (frame_timeout_ms < 1 || frame_timeout_ms > kMaxFrameTimeoutMs) {
    return core::InvalidArgument("frame_timeout_ms must be within [1, 60000] (0 = configured)");
  }
  if (!config_.enabled) {
    return core::FailedPrecondition(
        "no Kinect found: capture is disabled in the daemon's configuration (capture.enabled); "
        "classify a file instead");
  }
  AFF_RETURN_IF_ERROR(Lock(deadline, cancelled));
  std::unique_lock lock(mutex_, std::adopt_lock);

  const auto start = Clock::now();
  if (!source_) {
    auto opened = factory_();
    if (!opened.ok()) {
      SetKinectConnected(false);
      return opened.status();
    }
    source_ = std::move(opened).value();
    SetKinectConnected(true);
  }
  auto grabbed = core::GrabFrames(*source_, frames, std::chrono::milliseconds(frame_timeout_ms));
  if (!grabbed.ok()) {
    // A stream that stopped delivering is not trusted again: reopen on the next call.
    if (grabbed.status().code() == core::StatusCode::kUnavailable) {
      source_.reset();
      SetKinectConnected(false);
    }
    return grabbed.status();
  }
  core::AveragingOptions averaging;
  averaging.min_valid_fraction = config_.min_valid_fraction;
  AFF_ASSIGN_OR_RETURN(core::Cloud cloud,
                       grabbed->size() == 1
                           ? core::DepthToCloud(grabbed->front(), config_.intrinsics)
                           : core::DepthToCloudAveraged(*grabbed, config_.intrinsics, averaging));

  CapturedCloud out;
  out.frames = frames;
  out.timestamp_us = grabbed->back().timestamp_us;
  out.device_timestamp = grabbed->back().device_timestamp;
  for (const core::Point& p : cloud.points) out.valid_points += p.allFinite() ? 1 : 0;
  out.cloud = std::move(cloud);
  out.capture_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return out;
}

}  // namespace affordance::server
