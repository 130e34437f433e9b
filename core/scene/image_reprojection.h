#pragma once
// Re-projection of an unorganized single-view depth frame to its image: a Kinect frame handed over
// as a plain list of points (its invalid pixels dropped, its layout lost) is put back on the
// sensor's pixel grid, so the image stages of core/scene (depth edges, occlusion merge) run on it.
//
// Contract: a point p = (x, y, z), z > 0, belongs to pixel (u, v) = (fx x / z + cx, fy y / z + cy)
// of a width x height image (core/capture/frame_source.h's pinhole model). A cloud re-projects
// under one candidate camera when (a) every finite point has z > 0 and lands inside the image,
// (b) at least min_on_grid_fraction of them land within max_offset_px of a pixel centre (points
// back-projected from a depth image do; a resampled, filtered or fused cloud does not), and (c) no
// two points land on the same pixel (one view, not several). The first candidate that passes wins;
// none passing means the frame does not re-project and callers keep the unorganized path.
// Pure function, thread-safe.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/capture/frame_source.h"
#include "core/cloud.h"

namespace affordance::core::scene_internal {

struct ReprojectionCamera {
  CameraIntrinsics intrinsics;
  std::uint32_t width = 640;
  std::uint32_t height = 480;
};

// The Kinect v1 at 640x480 as its drivers back-project it: OpenNI's default registered depth
// camera (f = 525 px, the intrinsics PCL's OpenNI grabber and the mOSD frames use), then the
// documented depth camera (f = 575.8 px, CameraIntrinsics::KinectV1()).
std::vector<ReprojectionCamera> KinectV1Cameras();

struct ReprojectionOptions {
  std::vector<ReprojectionCamera> cameras = KinectV1Cameras();
  float max_offset_px = 0.05f;         // a back-projected pixel re-projects to within this
  float min_on_grid_fraction = 0.99f;  // of the finite points
};

struct ReprojectedFrame {
  Cloud image;                        // organized width x height; NaN where no point landed
  std::vector<std::uint32_t> source;  // per pixel: the input index, or kNoSource
  ReprojectionCamera camera;          // the candidate that re-projected the frame
  static constexpr std::uint32_t kNoSource = 0xffffffffu;
};

// The organized image of an unorganized cloud (rgb and label carried along), or nullopt when the
// cloud is organized already, holds no finite point, or passes no candidate camera.
std::optional<ReprojectedFrame> ReprojectToImage(const Cloud& cloud,
                                                 const ReprojectionOptions& options = {});

}  // namespace affordance::core::scene_internal
