#include "core/primgeom/normals.h"

#include <cmath>
#include <numeric>
#include <vector>

#include "core/geometry/neighbourhood_pca.h"

namespace affordance::core::primgeom {
namespace {

Point TowardsViewpoint(const Point& p, const Point& viewpoint) {
  const Point v = viewpoint - p;
  const float norm = v.norm();
  return norm > 0 && std::isfinite(norm) ? Point(v / norm) : Point::UnitZ();
}

}  // namespace

Points EstimateNormals(const KdTree& tree, int k, const std::vector<int>& at,
                       const Point& viewpoint) {
  const Points& points = tree.points();
  Points normals(points.size(), Point::Zero());
  std::vector<int> neighbours;
  for (int i : at) {
    const Point& p = points[static_cast<std::size_t>(i)];
    tree.KNearest(p, k, &neighbours, nullptr);
    // Centred on the query point: keeps precision for far-away clouds.
    const NeighbourhoodPca pca = AnalyseNeighbourhood(points, neighbours, p);
    Point normal = pca.has_normal() ? pca.normal : TowardsViewpoint(p, viewpoint);
    if (normal.dot(viewpoint - p) < 0) normal = -normal;
    normals[static_cast<std::size_t>(i)] = normal;
  }
  return normals;
}

Points EstimateNormals(const KdTree& tree, int k, const Point& viewpoint) {
  std::vector<int> all(tree.size());
  std::iota(all.begin(), all.end(), 0);
  return EstimateNormals(tree, k, all, viewpoint);
}

}  // namespace affordance::core::primgeom
