// k-nearest PCA normals: one estimator, oriented towards a viewpoint for PrimGeom, and computed
// on first use and cached per point by KdTree::Normal() (the target side of point-to-plane ICP).
#include "core/search/normals.h"

#include <cmath>
#include <numeric>
#include <vector>

#include "core/geometry/neighbourhood_pca.h"

namespace affordance::core {
namespace {

constexpr std::uint8_t kEmpty = 0, kWriting = 1, kReady = 2;

Point TowardsViewpoint(const Point& p, const Point& viewpoint) {
  const Point v = viewpoint - p;
  const float norm = v.norm();
  return norm > 0 && std::isfinite(norm) ? Point(v / norm) : Point::UnitZ();
}

}  // namespace

Point UnorientedNormal(const KdTree& tree, int index, int k) {
  thread_local std::vector<int> neighbours;
  const Point& p = tree.points()[static_cast<std::size_t>(index)];
  tree.KNearest(p, k, &neighbours, nullptr);
  // Centred on the query point: keeps precision for far-away clouds.
  return AnalyseNeighbourhood(tree.points(), neighbours, p).normal;
}

Points EstimateNormals(const KdTree& tree, int k, const std::vector<int>& at,
                       const Point& viewpoint) {
  const Points& points = tree.points();
  Points normals(points.size(), Point::Zero());
  for (int i : at) {
    const Point& p = points[static_cast<std::size_t>(i)];
    Point normal = UnorientedNormal(tree, i, k);
    if (normal.isZero()) normal = TowardsViewpoint(p, viewpoint);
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

Eigen::Vector3f KdTree::Normal(int index) const {
  if (!normal_cache_ || index < 0 || static_cast<std::size_t>(index) >= points_.size())
    return Eigen::Vector3f::Zero();
  NormalCache& cache = *normal_cache_;
  std::call_once(cache.allocated, [&] {
    cache.state.reset(new std::atomic<std::uint8_t>[points_.size()]());
    cache.normals.resize(points_.size());
  });
  std::atomic<std::uint8_t>& state = cache.state[index];
  if (state.load(std::memory_order_acquire) == kReady) return cache.normals[index];
  const Eigen::Vector3f normal = UnorientedNormal(*this, index, kNormalNeighbours);
  std::uint8_t expected = kEmpty;
  if (state.compare_exchange_strong(expected, kWriting, std::memory_order_acquire)) {
    cache.normals[index] = normal;
    state.store(kReady, std::memory_order_release);
  }
  return normal;
}

}  // namespace affordance::core
