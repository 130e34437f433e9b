#include "core/scene/ray_bulge.h"

#include <algorithm>
#include <cmath>

namespace affordance::core::scene_internal {

std::optional<float> RayBulge(const Points& points, const std::vector<std::uint32_t>& segment,
                              const RayBulgeOptions& options) {
  if (segment.empty()) return std::nullopt;
  const std::size_t stride =
      std::max<std::size_t>(segment.size() / std::max(options.max_points, 1), 1);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t k = 0; k < segment.size(); k += stride, ++n)
    sum += points[segment[k]].cast<double>();
  const Eigen::Vector3f centroid = (sum / static_cast<double>(n)).cast<float>();
  const float centroid_depth = centroid.norm();
  if (!(centroid_depth > 0)) return std::nullopt;
  const Eigen::Vector3f ray = centroid / centroid_depth;
  // Depth along the ray and squared distance from it, per read point.
  std::vector<float> depth, lateral_sq;
  depth.reserve(n);
  lateral_sq.reserve(n);
  double spread_sq = 0;
  for (std::size_t k = 0; k < segment.size(); k += stride) {
    const Eigen::Vector3f& p = points[segment[k]];
    const float t = p.dot(ray);
    const float l2 = std::max((p - t * ray).squaredNorm(), 0.0f);
    depth.push_back(t);
    lateral_sq.push_back(l2);
    spread_sq += l2;
  }
  const float spread = static_cast<float>(std::sqrt(spread_sq / static_cast<double>(n)));
  if (!(spread > 0)) return std::nullopt;
  const float core_sq = options.core_fraction * options.core_fraction * spread * spread;
  double core_depth = 0;
  int core = 0;
  for (std::size_t k = 0; k < depth.size(); ++k) {
    if (lateral_sq[k] > core_sq) continue;
    core_depth += depth[k];
    ++core;
  }
  if (core < options.min_core_points) return std::nullopt;
  const float surface_depth = static_cast<float>(core_depth / core);
  return (ray.dot(centroid) - surface_depth) / spread;
}

}  // namespace affordance::core::scene_internal
