#pragma once
// 2-D convex hull of a plane's inliers in the plane's own coordinates, to test whether a point
// stands over the support (internal to core/scene).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/cloud.h"

namespace affordance::core::scene_internal {

class SupportHull {
 public:
  // normal: unit plane normal; the hull is that of the inliers projected onto the plane.
  SupportHull(const Points& points, const std::vector<std::uint32_t>& inliers,
              const Eigen::Vector3f& normal);
  // True if p's projection lies inside the hull grown by margin (metres).
  bool Contains(const Point& p, float margin) const;
  bool empty() const { return hull_.size() < 3; }

 private:
  Eigen::Vector2f Project(const Point& p) const { return {u_.dot(p), v_.dot(p)}; }
  Eigen::Vector3f u_, v_;
  std::vector<Eigen::Vector2f> hull_;  // counter-clockwise
  std::vector<float> edge_length_;     // of the edge from hull_[i] to the next vertex
};

}  // namespace affordance::core::scene_internal
