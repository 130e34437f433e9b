#include "core/primgeom/hull_2d.h"

#include <algorithm>
#include <cmath>

namespace affordance::core::primgeom {
namespace {

// > 0 when o -> a -> b turns left (counter-clockwise), 0 when collinear.
double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

std::vector<Eigen::Vector2d> ConvexHull2D(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  const std::size_t n = points.size();
  if (n < 3) return points;
  // Lower chain left to right, then upper chain right to left; a point that does not turn
  // strictly left is dropped, so collinear points never become vertices.
  std::vector<Eigen::Vector2d> hull(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = n - 1; i-- > 0;) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point is the first again
  return hull;
}

double PolygonArea(const std::vector<Eigen::Vector2d>& ring) {
  if (ring.size() < 3) return 0;
  double twice_area = 0;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    twice_area += ring[j].x() * ring[i].y() - ring[i].x() * ring[j].y();
  }
  return 0.5 * std::abs(twice_area);
}

}  // namespace affordance::core::primgeom
