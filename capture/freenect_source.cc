#include "capture/freenect_source.h"

#include <libfreenect.h>
#include <sys/time.h>

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace affordance::capture {
namespace {

constexpr std::uint32_t kWidth = 640;
constexpr std::uint32_t kHeight = 480;
constexpr int kLibusbErrorInterrupted = -10;  // LIBUSB_ERROR_INTERRUPTED: retry, not a failure

void DiscardLog(freenect_context* /*ctx*/, freenect_loglevel /*level*/, const char* /*msg*/) {}

std::int64_t NowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

struct FreenectSource::Impl {
  FreenectOptions options;
  freenect_context* ctx = nullptr;
  freenect_device* dev = nullptr;
  std::thread events;
  std::atomic<bool> stop{false};

  std::mutex mu;
  std::condition_variable ready_cv;
  // Staging, written by the event thread's callbacks under mu.
  std::vector<std::uint16_t> depth;
  std::vector<std::uint8_t> rgb;
  std::uint32_t depth_timestamp = 0;
  bool depth_new = false, rgb_new = false;
  // Published frame and stream state, under mu.
  core::DepthFrame ready;
  bool has_ready = false;
  core::Status failure;  // OK while the stream runs

  ~Impl() {
    stop = true;
    if (events.joinable()) events.join();
    if (dev != nullptr) {
      freenect_stop_depth(dev);
      if (options.with_rgb) freenect_stop_video(dev);
      freenect_close_device(dev);
    }
    if (ctx != nullptr) freenect_shutdown(ctx);
  }

  // Called with mu held: publishes a frame once depth (and colour, if wanted) are fresh.
  void MaybePublish() {
    if (!depth_new || (options.with_rgb && !rgb_new)) return;
    core::DepthFrame frame;
    frame.width = kWidth;
    frame.height = kHeight;
    frame.encoding = core::DepthEncoding::kKinectDisparity11Bit;
    frame.depth = depth;
    if (options.with_rgb) frame.rgb = rgb;
    frame.intrinsics = options.intrinsics;
    frame.timestamp_us = NowMicros();
    frame.device_timestamp = depth_timestamp;
    ready = std::move(frame);
    has_ready = true;
    depth_new = rgb_new = false;
    ready_cv.notify_all();
  }

  static void OnDepth(freenect_device* dev, void* data, std::uint32_t timestamp) {
    auto* self = static_cast<Impl*>(freenect_get_user(dev));
    if (self == nullptr || data == nullptr) return;
    std::lock_guard<std::mutex> lock(self->mu);
    self->depth.resize(std::size_t{kWidth} * kHeight);
    std::memcpy(self->depth.data(), data, self->depth.size() * sizeof(std::uint16_t));
    self->depth_timestamp = timestamp;
    self->depth_new = true;
    self->MaybePublish();
  }

  static void OnVideo(freenect_device* dev, void* data, std::uint32_t /*timestamp*/) {
    auto* self = static_cast<Impl*>(freenect_get_user(dev));
    if (self == nullptr || data == nullptr) return;
    std::lock_guard<std::mutex> lock(self->mu);
    self->rgb.resize(std::size_t{kWidth} * kHeight * 3);
    std::memcpy(self->rgb.data(), data, self->rgb.size());
    self->rgb_new = true;
    self->MaybePublish();
  }

  void RunEvents() {
    const auto poll_us = std::chrono::duration_cast<std::chrono::microseconds>(options.event_poll);
    while (!stop) {
      timeval tv{};
      tv.tv_sec = static_cast<time_t>(poll_us.count() / 1000000);
      tv.tv_usec = static_cast<suseconds_t>(poll_us.count() % 1000000);
      const int rc = freenect_process_events_timeout(ctx, &tv);
      if (rc < 0 && rc != kLibusbErrorInterrupted) {
        std::lock_guard<std::mutex> lock(mu);
        failure =
            core::Unavailable("Kinect stream ended (libfreenect error " + std::to_string(rc) + ")");
        ready_cv.notify_all();
        return;
      }
    }
  }
};

FreenectSource::FreenectSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FreenectSource::~FreenectSource() = default;

core::StatusOr<std::unique_ptr<FreenectSource>> FreenectSource::Open(
    const FreenectOptions& options) {
  if (options.device_index < 0) return core::InvalidArgument("negative Kinect device index");
  if (options.event_poll.count() <= 0) return core::InvalidArgument("event_poll must be > 0");
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  if (freenect_init(&impl->ctx, nullptr) < 0) {
    impl->ctx = nullptr;
    return core::FailedPrecondition("no Kinect found (libfreenect could not initialise USB)");
  }
  freenect_set_log_callback(impl->ctx, &DiscardLog);
  freenect_set_log_level(impl->ctx, FREENECT_LOG_FATAL);
  freenect_select_subdevices(impl->ctx, FREENECT_DEVICE_CAMERA);
  const int devices = freenect_num_devices(impl->ctx);
  if (devices <= options.device_index) {
    return core::FailedPrecondition(
        "no Kinect found (" + std::to_string(devices < 0 ? 0 : devices) +
        " device(s), wanted index " + std::to_string(options.device_index) +
        "): plug one in (with its own power supply) or classify a file instead");
  }
  if (freenect_open_device(impl->ctx, &impl->dev, options.device_index) < 0) {
    impl->dev = nullptr;
    return core::FailedPrecondition("no Kinect found: cannot open device " +
                                    std::to_string(options.device_index) +
                                    " (in use, or no permission on its USB node)");
  }
  freenect_set_user(impl->dev, impl.get());
  freenect_set_depth_callback(impl->dev, &Impl::OnDepth);
  const freenect_frame_mode depth_mode =
      freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT);
  if (!depth_mode.is_valid || freenect_set_depth_mode(impl->dev, depth_mode) < 0) {
    return core::FailedPrecondition("Kinect refused the 640x480 11-bit depth mode");
  }
  if (options.with_rgb) {
    freenect_set_video_callback(impl->dev, &Impl::OnVideo);
    const freenect_frame_mode video_mode =
        freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB);
    if (!video_mode.is_valid || freenect_set_video_mode(impl->dev, video_mode) < 0) {
      return core::FailedPrecondition("Kinect refused the 640x480 RGB video mode");
    }
  }
  if (freenect_start_depth(impl->dev) < 0) {
    return core::Unavailable("Kinect depth stream did not start");
  }
  if (options.with_rgb && freenect_start_video(impl->dev) < 0) {
    return core::Unavailable("Kinect video stream did not start");
  }
  Impl* raw = impl.get();
  impl->events = std::thread([raw] { raw->RunEvents(); });
  return std::unique_ptr<FreenectSource>(new FreenectSource(std::move(impl)));
}

core::StatusOr<core::DepthFrame> FreenectSource::Next(std::chrono::milliseconds timeout) {
  Impl& s = *impl_;
  std::unique_lock<std::mutex> lock(s.mu);
  s.ready_cv.wait_for(lock, timeout, [&s] { return s.has_ready || !s.failure.ok(); });
  if (s.has_ready) {
    s.has_ready = false;
    return std::move(s.ready);
  }
  AFF_RETURN_IF_ERROR(s.failure);
  return core::Unavailable("no frame from the Kinect within " + std::to_string(timeout.count()) +
                           " ms");
}

}  // namespace affordance::capture
