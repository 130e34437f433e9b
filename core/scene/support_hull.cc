#include "core/scene/support_hull.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>

#include "core/util/stable_radix_sort.h"

namespace affordance::core::scene_internal {
namespace {

float Cross(const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// An unsigned integer in the order of the float (IEEE 754 sign-magnitude mapped to unsigned
// order), -0 as +0 since they compare equal.
std::uint64_t OrderKey(float f) {
  if (f == 0) f = 0;
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return (u & 0x80000000u) != 0 ? ~u : (u | 0x80000000u);
}

// pts by x, then y: a radix sort by x, then each run of equal x by y. Equal points are
// interchangeable (the same values, up to the sign of a zero, which changes no test of the hull),
// so this is the order of any sort by that comparison.
void SortLexicographically(std::vector<Eigen::Vector2f>* pts) {
  std::vector<KeyedIndex> items(pts->size()), scratch;
  for (std::size_t i = 0; i < pts->size(); ++i)
    items[i] = {OrderKey((*pts)[i].x()), static_cast<std::uint32_t>(i)};
  StableRadixSortByKey(&items, &scratch);
  std::vector<Eigen::Vector2f> sorted(pts->size());
  for (std::size_t i = 0; i < items.size(); ++i) sorted[i] = (*pts)[items[i].value];
  for (std::size_t begin = 0, end = 0; begin < items.size(); begin = end) {
    for (end = begin + 1; end < items.size() && items[end].key == items[begin].key;) ++end;
    if (end - begin > 1) {
      std::sort(sorted.begin() + static_cast<std::ptrdiff_t>(begin),
                sorted.begin() + static_cast<std::ptrdiff_t>(end),
                [](const Eigen::Vector2f& a, const Eigen::Vector2f& b) { return a.y() < b.y(); });
    }
  }
  pts->swap(sorted);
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
  SortLexicographically(&pts);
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
  edge_length_.resize(hull_.size());
  for (std::size_t i = 0; i < hull_.size(); ++i)
    edge_length_[i] = (hull_[(i + 1) % hull_.size()] - hull_[i]).norm();
}

bool SupportHull::Contains(const Point& p, float margin) const {
  if (empty()) return false;
  const Eigen::Vector2f q = Project(p);
  for (std::size_t i = 0; i < hull_.size(); ++i) {
    const Eigen::Vector2f& a = hull_[i];
    const Eigen::Vector2f& b = hull_[i + 1 < hull_.size() ? i + 1 : 0];
    const float length = edge_length_[i];
    if (length <= 0) continue;
    // Signed distance to the left of the edge (inside for a counter-clockwise hull).
    if (Cross(a, b, q) / length < -margin) return false;
  }
  return true;
}

}  // namespace affordance::core::scene_internal
