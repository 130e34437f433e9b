#include "core/virtual_sensor/sensor_render.h"

#include <cmath>
#include <string>

namespace affordance::core {

Status RenderForSensor(const std::vector<PlacedMesh>& scene,
                       const Eigen::Isometry3f& camera_from_world,
                       const CameraIntrinsics& intrinsics, ImageSize size, const char* sensor,
                       DepthRender* out) {
  for (const PlacedMesh& placed : scene)
    if (placed.mesh == nullptr)
      return InvalidArgument(std::string(sensor) + ": scene holds no mesh");
  Rasterize(scene, camera_from_world, intrinsics, size, out);
  return Status::Ok();
}

GrazingDropout::GrazingDropout(float start_deg, float end_deg)
    : cos_start_(std::cos(start_deg * static_cast<float>(M_PI) / 180)),
      cos_end_(std::cos(end_deg * static_cast<float>(M_PI) / 180)) {}

bool GrazingDropout::Returns(const DepthRender& render, const CameraIntrinsics& k, int u, int v,
                             std::size_t i, std::mt19937_64& rng,
                             std::uniform_real_distribution<float>& uniform) const {
  const Eigen::Vector3f ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.f);
  const float cos_incidence = std::abs(render.face_normal[render.face[i]].dot(ray)) / ray.norm();
  if (cos_incidence >= cos_start_) return true;
  const float keep =
      cos_start_ > cos_end_ ? (cos_incidence - cos_end_) / (cos_start_ - cos_end_) : 0.f;
  return uniform(rng) < keep;
}

}  // namespace affordance::core
