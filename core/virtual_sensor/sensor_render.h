#pragma once
// What every virtual depth sensor does first: the scene rasterised from the sensor's pose, and
// the missing returns at grazing incidence (the reflected light falls off as the surface turns
// away from the ray). Shared by the Kinect (kinect_model.h) and time-of-flight (tof_model.h)
// models.
#include <Eigen/Geometry>
#include <cstddef>
#include <random>
#include <vector>

#include "core/status.h"
#include "core/virtual_sensor/rasterizer.h"

namespace affordance::core {

// Rasterize, after checking that every placed mesh is set: InvalidArgument "<sensor>: scene holds
// no mesh" otherwise.
Status RenderForSensor(const std::vector<PlacedMesh>& scene,
                       const Eigen::Isometry3f& camera_from_world,
                       const CameraIntrinsics& intrinsics, ImageSize size, const char* sensor,
                       DepthRender* out);

// Returns fade out between two incidence angles: every return below start_deg, none beyond
// end_deg, the share kept falling linearly in the cosine between.
class GrazingDropout {
 public:
  GrazingDropout(float start_deg, float end_deg);
  // Whether the hit pixel `i` = (u, v) of `render` returns; draws from `uniform` only inside the
  // fading band.
  bool Returns(const DepthRender& render, const CameraIntrinsics& k, int u, int v, std::size_t i,
               std::mt19937_64& rng, std::uniform_real_distribution<float>& uniform) const;

 private:
  float cos_start_, cos_end_;
};

}  // namespace affordance::core
