#pragma once
// The daemon's Kinect: a core::FrameSource opened lazily on the first capture and kept open,
// frames turned into an organized cloud (optionally the pixel-wise average of several frames).
//
// Contract (the RPCs' documented codes):
//   - capture disabled, no device, no USB access -> FailedPrecondition "no Kinect found ..."; the
//     next call tries again (a Kinect plugged in later is picked up);
//   - no frame within the timeout, stream ended, device lost -> Unavailable; the source is
//     dropped, so the next call reopens the device;
//   - one capture at a time: a caller finding the camera busy waits for it, at most
//     capture.max_wait_ms and never past its deadline, then gets ResourceExhausted
//     "the Kinect is busy"; a caller that cancels while waiting gets Cancelled;
//   - frames outside [1, capture.max_frames] or a timeout outside [1, 60000] ms -> InvalidArgument.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

#include "config/daemon_config.h"
#include "core/capture/frame_source.h"
#include "core/cloud.h"
#include "core/learning/learner.h"
#include "core/status.h"

namespace affordance::server {

using FrameSourceFactory = std::function<core::StatusOr<std::unique_ptr<core::FrameSource>>()>;

// capture::FreenectSource with the configured device, colour and intrinsics.
FrameSourceFactory FreenectSourceFactory(const CaptureConfig& config);

struct CapturedCloud {
  core::Cloud cloud;  // organized width x height, NaN where no reading
  int frames = 0;
  std::size_t valid_points = 0;
  std::int64_t timestamp_us = 0;  // of the last frame
  std::uint32_t device_timestamp = 0;
  double capture_ms = 0;  // waiting for the camera excluded
};

class KinectCamera {
 public:
  KinectCamera(CaptureConfig config, FrameSourceFactory factory);
  ~KinectCamera();

  // frames / frame_timeout_ms: 0 = configured.
  core::StatusOr<CapturedCloud> Capture(int frames, int frame_timeout_ms,
                                        std::chrono::system_clock::time_point deadline,
                                        const core::CancelFn& cancelled);

 private:
  core::Status Lock(std::chrono::system_clock::time_point deadline,
                    const core::CancelFn& cancelled);

  const CaptureConfig config_;
  const FrameSourceFactory factory_;
  std::timed_mutex mutex_;                     // held for a whole capture
  std::unique_ptr<core::FrameSource> source_;  // guarded by mutex_; null until opened
};

}  // namespace affordance::server
