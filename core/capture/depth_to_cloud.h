#pragma once
// Depth image -> organized core::Cloud (metres, sensor frame, NaN where there is no reading).
// Pure functions, thread-safe.
#include <chrono>
#include <cstdint>
#include <vector>

#include "core/capture/frame_source.h"
#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

// Kinect v1 raw 11-bit disparity -> depth in metres with the common linear-inverse model
// depth_m = 1 / (raw * -0.0030711016 + 3.3309495161). NaN for 2047 (no reading) and for raw
// values whose model depth is not positive (raw >= 1085).
float KinectDisparityToMetres(std::uint16_t raw);

// Depth of one pixel in metres (NaN if no reading), for either encoding.
float DepthToMetres(std::uint16_t value, DepthEncoding encoding);

// Back-projects every pixel: z = depth, x = (u - cx) z / fx, y = (v - cy) z / fy. The cloud is
// organized (width x height of the frame); invalid pixels are NaN. When the frame has colour of
// the same size, Cloud::rgb gets 0x00RRGGBB per pixel (pixel-aligned, not registered).
// InvalidArgument for inconsistent sizes or non-positive / non-finite focal lengths.
StatusOr<Cloud> DepthToCloud(const DepthFrame& frame, const CameraIntrinsics& intrinsics);

struct AveragingOptions {
  // A pixel is kept when at least this fraction of the frames has a reading there; its depth is
  // the mean metric depth over those frames.
  float min_valid_fraction = 0.5f;
};

// Averages N frames of the same size pixel-wise (reduces the Kinect's depth noise), then
// back-projects as DepthToCloud. Colour from the last frame that has colour.
StatusOr<Cloud> DepthToCloudAveraged(const std::vector<DepthFrame>& frames,
                                     const CameraIntrinsics& intrinsics,
                                     const AveragingOptions& options = {});

// Pulls `count` frames from `source` (each within `timeout`); the source's error otherwise.
StatusOr<std::vector<DepthFrame>> GrabFrames(FrameSource& source, int count,
                                             std::chrono::milliseconds timeout);

}  // namespace affordance::core
