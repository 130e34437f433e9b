#include "core/scene/support_hull.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace affordance::core::scene_internal {
namespace {

float Cross(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

SupportHull::SupportHull(const Points& points, const std::vector<std::uint32_t>& inliers,
                         const Eigen::Vector3f& normal) {
  const Eigen::Vector3f helper =
      std::abs(normal.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  u_ = normal.cross(helper).normalized();
  v_ = normal.cross(u_);
  std::vector<Eigen::Vector2f> pts;
  pts.reserve(inliers.size());
  for (std::uint32_t i : inliers) pts.push_back(Project(points[i]));
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return;
  // Andrew's monotone chain.
  std::vector<Eigen::Vector2f> hull(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  hull_ = std::move(hull);
}

bool SupportHull::Contains(const Point& p, float margin) const {
  if (empty()) return false;
  const Eigen::Vector2f q = Project(p);
  for (std::size_t i = 0; i < hull_.size(); ++i) {
    const Eigen::Vector2f& a = hull_[i];
    const Eigen::Vector2f& b = hull_[(i + 1) % hull_.size()];
    const Eigen::Vector2f edge = b - a;
    const float length = edge.norm();
    if (length <= 0) continue;
    // Signed distance to the left of the edge (inside for a counter-clockwise hull).
    if (Cross(a, b, q) / length < -margin) return false;
  }
  return true;
}

}  // namespace affordance::core::scene_internal
