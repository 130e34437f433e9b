#pragma once
// Kinect v1 through libfreenect's asynchronous API: freenect_process_events_timeout runs on a
// thread of its own; depth (FREENECT_DEPTH_11BIT, 640x480) and RGB frames are handed to Next()
// through a condition variable. libfreenect stays out of this header.
//
// Errors: no device (or no USB access) -> FailedPrecondition "no Kinect found"; no frame within
// the timeout, or the stream has ended (device unplugged, end of a fakenect replay) ->
// Unavailable. libfreenect's own logging is silenced (freenect_set_log_callback).
#include <chrono>
#include <memory>

#include "core/capture/frame_source.h"
#include "core/status.h"

namespace affordance::capture {

struct FreenectOptions {
  int device_index = 0;
  // Also stream RGB; a frame is then published once both a depth and a colour image newer than
  // the previous frame have arrived (the colour image is the Kinect's own, not registered).
  bool with_rgb = true;
  core::CameraIntrinsics intrinsics = core::CameraIntrinsics::KinectV1();
  // How long one freenect_process_events_timeout call may block (bounds shutdown latency).
  std::chrono::milliseconds event_poll{50};
};

class FreenectSource : public core::FrameSource {
 public:
  static core::StatusOr<std::unique_ptr<FreenectSource>> Open(const FreenectOptions& options = {});
  ~FreenectSource() override;  // stops the streams and the event thread, closes the device
  FreenectSource(const FreenectSource&) = delete;
  FreenectSource& operator=(const FreenectSource&) = delete;

  // The newest frame not returned before (frames arriving while nobody calls Next are dropped,
  // only the latest is kept). Thread-safe.
  core::StatusOr<core::DepthFrame> Next(std::chrono::milliseconds timeout) override;

  struct Impl;

 private:
  explicit FreenectSource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace affordance::capture
