#include "core/primgeom/type_selection.h"

#include <algorithm>
#include <cmath>

#include "core/primgeom/convex_hull.h"
#include "core/primgeom/shape_stats.h"

namespace affordance::core::primgeom {
namespace {

Points Gather(const Points& cloud, const std::vector<int>& indices) {
  Points out;
  out.reserve(indices.size());
  for (int i : indices) out.push_back(cloud[i]);
  return out;
}

// Complexity rank (number of model parameters): plane < sphere < cylinder < cone.
int Rank(PrimitiveType type) { return static_cast<int>(type); }

bool Realistic(const Candidate& c, const Points& cloud, const ShapeStats& fitted,
               const PrimGeomConfig& config) {
  const float largest_extent = fitted.extent(0);
  const bool plausibility = config.reject_implausible_shapes;
  switch (c.type) {
    case PrimitiveType::kPlane: {
      const Point normal(c.coefficients[0], c.coefficients[1], c.coefficients[2]);
      return PlanarHullArea(Gather(cloud, c.inliers), normal) <= config.max_plane_area_m2;
    }
    case PrimitiveType::kSphere:
    case PrimitiveType::kCylinder: {
      const float r = c.coefficients[c.type == PrimitiveType::kSphere ? 3 : 6];
      if (!(r <= config.max_radius_m)) return false;
      return !plausibility || r <= config.max_radius_to_extent * largest_extent;
    }
    case PrimitiveType::kCone: {
      if (!(ConeVolume(c.coefficients, cloud, c.inliers) <= config.max_cone_volume_m3)) {
        return false;
      }
      if (!plausibility) return true;
      const float angle = c.coefficients[6];
      const Point apex(c.coefficients[0], c.coefficients[1], c.coefficients[2]);
      return angle >= config.min_cone_half_angle_rad && angle <= config.max_cone_half_angle_rad &&
             (apex - fitted.centroid).norm() <= config.max_apex_to_extent * largest_extent;
    }
  }
  return false;
}

}  // namespace

float ConeVolume(const Coefficients& cone, const Points& cloud, const std::vector<int>& inliers) {
  const Point apex(cone[0], cone[1], cone[2]);
  const Point axis(cone[3], cone[4], cone[5]);
  float height = 0;
  for (int i : inliers) height = std::max(height, axis.dot(cloud[i] - apex));
  const float r = height * std::tan(cone[6]);
  return static_cast<float>(M_PI / 3.0) * r * r * height;
}

std::optional<std::size_t> SelectCandidate(const std::vector<Candidate>& candidates,
                                           const Points& cloud, const std::vector<int>& fitted,
                                           const PrimGeomConfig& config) {
  const ShapeStats stats = ComputeShapeStats(Gather(cloud, fitted));
  // Simplest first; a more complex type replaces the winner only with clearly more inliers.
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return Rank(candidates[a].type) < Rank(candidates[b].type);
  });
  std::optional<std::size_t> best;
  const float factor = 1.f + std::max(0.f, config.simpler_model_margin);
  for (std::size_t i : order) {
    const Candidate& c = candidates[i];
    if (c.inliers.empty()) continue;
    if (best && !(static_cast<float>(c.inliers.size()) >
                  factor * static_cast<float>(candidates[*best].inliers.size()))) {
      continue;
    }
    if (Realistic(c, cloud, stats, config)) best = i;
  }
  return best;
}

}  // namespace affordance::core::primgeom
