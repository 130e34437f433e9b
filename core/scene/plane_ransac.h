#pragma once
// A small RANSAC plane fit (internal to core/scene; core/primgeom has the general primitives).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/cloud.h"

namespace affordance::core::scene_internal {

struct PlaneModel {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit
  float offset = 0;                                   // normal . p + offset = signed distance
  float Distance(const Point& p) const { return normal.dot(p) + offset; }
};

struct PlaneRansacOptions {
  float distance_m = 0.01f;  // inlier distance
  int iterations = 300;
  std::size_t score_sample = 4000;  // hypotheses are scored on at most this many candidates
  std::uint32_t seed = 42;
};

struct PlaneFit {
  PlaneModel plane;
  std::vector<std::uint32_t> inliers;  // subset of the candidates
};

// Least-squares plane (PCA) through the points; nullopt when fewer than 3 or degenerate.
std::optional<PlaneModel> FitPlaneLeastSquares(const Points& points,
                                               const std::vector<std::uint32_t>& indices);

// Best plane over `candidates` (indices into points) by inlier count, refined by least squares
// on its inliers. nullopt when there are fewer than 3 candidates or all samples are degenerate.
std::optional<PlaneFit> FitPlaneRansac(const Points& points,
                                       const std::vector<std::uint32_t>& candidates,
                                       const PlaneRansacOptions& options);

}  // namespace affordance::core::scene_internal
