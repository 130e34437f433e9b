#pragma once
// A source of depth frames in core terms (no libfreenect here): raw Kinect v1 11-bit disparity or
// metric depth, optional colour, the depth camera's intrinsics and timestamps. Adapters (capture/,
// the replay source) implement FrameSource; DepthToCloud (depth_to_cloud.h) turns a frame into a
// core::Cloud.
#include <chrono>
#include <cstdint>
#include <vector>

#include "core/status.h"

namespace affordance::core {

// Pinhole model of the depth camera: u = fx * x / z + cx, v = fy * y / z + cy (pixels; x right,
// y down, z forward, metres).
struct CameraIntrinsics {
  float fx = 575.8f;  // documented Kinect v1 depth camera focal length at 640x480
  float fy = 575.8f;
  float cx = 319.5f;
  float cy = 239.5f;

  static CameraIntrinsics KinectV1() { return {}; }
};

enum class DepthEncoding {
  kKinectDisparity11Bit,  // raw Kinect v1 value 0..2047, 2047 = no reading (FREENECT_DEPTH_11BIT)
  kMillimetres,           // metric depth in mm, 0 = no reading (e.g. FREENECT_DEPTH_MM)
};

struct DepthFrame {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  DepthEncoding encoding = DepthEncoding::kKinectDisparity11Bit;
  std::vector<std::uint16_t> depth;  // row-major, width*height values
  // Empty, or width*height*3 bytes R,G,B in the colour camera's own pixel grid (not registered
  // to the depth image: the Kinect's two cameras are ~2.5 cm apart).
  std::vector<std::uint8_t> rgb;
  CameraIntrinsics intrinsics;         // of the depth camera
  std::int64_t timestamp_us = 0;       // host (or recording) time, microseconds
  std::uint32_t device_timestamp = 0;  // the sensor's own clock, as reported by it
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame not yet returned. Unavailable when none arrives within `timeout` or when the
  // stream has ended (device lost, end of a recording); other codes are source-specific.
  virtual StatusOr<DepthFrame> Next(std::chrono::milliseconds timeout) = 0;
};

}  // namespace affordance::core
