#pragma once
// The straightforward renderer: one ray per pixel centre against every triangle (Moller-Trumbore;
// each mesh's camera-frame bounding box culls first). Slow but independent of the rasteriser's
// screen-space arithmetic: the reference it is tested and benchmarked against.
#include <vector>

#include "core/virtual_sensor/rasterizer.h"

namespace affordance::core {

// Same contract and output as Rasterize.
void RayCast(const std::vector<PlacedMesh>& scene, const Eigen::Isometry3f& camera_from_world,
             const CameraIntrinsics& intrinsics, ImageSize size, DepthRender* out);

}  // namespace affordance::core
