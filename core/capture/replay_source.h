#pragma once
// Replays a libfreenect `record` directory (the layout fakenect reads) without libfreenect:
// INDEX.txt lists files in recording order, named <type>-<seconds>-<device timestamp>.<ext>,
// type 'd' = depth PGM (FREENECT_DEPTH_11BIT, 16-bit little-endian), 'r' = RGB PPM,
// 'a' = accelerometer dump (ignored). Each depth file becomes one DepthFrame, paired with the RGB
// file closest to it in recording time (if any).
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "core/capture/frame_source.h"
#include "core/status.h"

namespace affordance::core {

struct ReplayOptions {
  bool loop = false;     // restart at the end instead of returning Unavailable
  bool with_rgb = true;  // attach the paired colour image
  CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
};

class ReplaySource : public FrameSource {
 public:
  // NotFound when INDEX.txt is missing; InvalidArgument when it lists no depth frame or a
  // malformed file name.
  static StatusOr<std::unique_ptr<ReplaySource>> Open(const std::string& directory,
                                                      const ReplayOptions& options = {});

  // Reads the next depth file (the timeout is irrelevant for files). Unavailable at the end of
  // the recording (unless looping); NotFound / InvalidArgument for a missing or malformed file,
  // which is then skipped by the following call.
  StatusOr<DepthFrame> Next(std::chrono::milliseconds timeout) override;

  std::size_t frame_count() const { return frames_.size(); }

 private:
  struct Entry {
    std::string depth_file;
    std::string rgb_file;  // empty if none
    double seconds = 0;
    std::uint32_t device_timestamp = 0;
  };
  ReplaySource(std::string directory, std::vector<Entry> frames, const ReplayOptions& options)
      : directory_(std::move(directory)), frames_(std::move(frames)), options_(options) {}

  std::string directory_;
  std::vector<Entry> frames_;
  ReplayOptions options_;
  std::size_t next_ = 0;
};

// One depth PGM as DepthFrame (kKinectDisparity11Bit, Kinect v1 intrinsics, no colour).
StatusOr<DepthFrame> ReadDepthPgmFile(const std::string& path);

}  // namespace affordance::core
