#include "core/virtual_sensor/view_sampling.h"

#include <cmath>
#include <random>

namespace affordance::core {
namespace {

Status CheckRange(const ViewRange& r, const char* name) {
  if (!(r.height_min_m >= 0 && r.height_min_m <= r.height_max_m && r.height_max_m <= 5 &&
        r.distance_min_m > 0 && r.distance_min_m <= r.distance_max_m && r.distance_max_m <= 10))
    return InvalidArgument(std::string("view sampling: ") + name +
                           " needs 0 <= height_min <= height_max <= 5 m and 0 < distance_min <= "
                           "distance_max <= 10 m");
  return Status::Ok();
}

}  // namespace

Status ViewSamplingConfig::Validate() const {
  if (views_per_mesh < 1 || views_per_mesh > 1000)
    return InvalidArgument("view sampling: views_per_mesh must be in 1..1000");
  AFF_RETURN_IF_ERROR(CheckRange(tabletop, "tabletop"));
  AFF_RETURN_IF_ERROR(CheckRange(furniture, "furniture"));
  if (!(furniture_min_height_m > 0))
    return InvalidArgument("view sampling: furniture_min_height_m must be positive");
  if (!(aim_jitter_m >= 0 && aim_jitter_m <= 1 && roll_jitter_deg >= 0 && roll_jitter_deg <= 45))
    return InvalidArgument("view sampling: aim_jitter_m in [0, 1], roll_jitter_deg in [0, 45]");
  return Status::Ok();
}

Eigen::Isometry3f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                         const Eigen::Vector3f& up) {
  const Eigen::Vector3f forward = (target - eye).normalized();
  Eigen::Vector3f right = forward.cross(up);
  if (right.norm() < 1e-6f) right = forward.unitOrthogonal();
  right.normalize();
  const Eigen::Vector3f down = forward.cross(right);
  Eigen::Matrix3f world_from_camera_rotation;
  world_from_camera_rotation << right, down, forward;
  Eigen::Isometry3f world_from_camera = Eigen::Isometry3f::Identity();
  world_from_camera.linear() = world_from_camera_rotation;
  world_from_camera.translation() = eye;
  return world_from_camera.inverse();
}

StatusOr<std::vector<Eigen::Isometry3f>> SampleViews(const MeshBounds& bounds,
                                                     const ViewSamplingConfig& config,
                                                     std::uint64_t seed) {
  AFF_RETURN_IF_ERROR(config.Validate());
  const bool furniture = bounds.size().z() >= config.furniture_min_height_m;
  const ViewRange& range = furniture ? config.furniture : config.tabletop;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  std::normal_distribution<float> gauss(0.f, 1.f);
  auto between = [&](float lo, float hi) { return lo + (hi - lo) * unit(rng); };
  const float two_pi = 2 * static_cast<float>(M_PI);
  const float offset = two_pi * unit(rng);
  const Eigen::Vector3f centre = bounds.centre();
  const float radius = 0.5f * std::hypot(bounds.size().x(), bounds.size().y());
  std::vector<Eigen::Isometry3f> views;
  for (int i = 0; i < config.views_per_mesh; ++i) {
    const float azimuth = offset + two_pi * (i + 0.5f * unit(rng)) / config.views_per_mesh;
    // The sensor never stands inside the object.
    const float distance =
        std::max(between(range.distance_min_m, range.distance_max_m), radius + 0.3f);
    const float height = bounds.min.z() + between(range.height_min_m, range.height_max_m);
    const Eigen::Vector3f eye(centre.x() + distance * std::cos(azimuth),
                              centre.y() + distance * std::sin(azimuth), height);
    const Eigen::Vector3f target =
        centre + config.aim_jitter_m * Eigen::Vector3f(gauss(rng), gauss(rng), gauss(rng));
    const float roll = config.roll_jitter_deg * static_cast<float>(M_PI) / 180 * gauss(rng);
    views.push_back(Eigen::AngleAxisf(roll, Eigen::Vector3f::UnitZ()) * LookAt(eye, target));
  }
  return views;
}

}  // namespace affordance::core
