#pragma once
// Every triangle of a scene in the camera frame, with its unit normal and mesh id: what both
// renderers (rasterizer.h, ray_caster.h) draw.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "core/virtual_sensor/rasterizer.h"

namespace affordance::core {

struct SceneFaces {
  std::vector<std::array<Eigen::Vector3f, 3>> corner;
  std::vector<Eigen::Vector3f> normal;  // zero for a degenerate triangle
  std::vector<std::uint32_t> id;
};

SceneFaces CameraFrameFaces(const std::vector<PlacedMesh>& scene,
                            const Eigen::Isometry3f& camera_from_world);

// The common start of both renderers: `out` sized and empty (depth +inf, no face) with the
// faces' normals and ids, and the faces to draw.
SceneFaces BeginRender(const std::vector<PlacedMesh>& scene,
                       const Eigen::Isometry3f& camera_from_world, ImageSize size,
                       DepthRender* out);

}  // namespace affordance::core
