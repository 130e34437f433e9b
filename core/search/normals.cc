// KdTree::Normal(): the surface normal at one point by PCA over its k nearest neighbours,
// computed on first use and cached per point (the target side of point-to-plane ICP).
#include <vector>

#include "core/geometry/neighbourhood_pca.h"
#include "core/search/kdtree.h"

namespace affordance::core {
namespace {

constexpr std::uint8_t kEmpty = 0, kWriting = 1, kReady = 2;

}  // namespace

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
  thread_local std::vector<int> neighbours;
  KNearest(points_[index], kNormalNeighbours, &neighbours, nullptr);
  const Eigen::Vector3f normal = AnalyseNeighbourhood(points_, neighbours, points_[index]).normal;
  std::uint8_t expected = kEmpty;
  if (state.compare_exchange_strong(expected, kWriting, std::memory_order_acquire)) {
    cache.normals[index] = normal;
    state.store(kReady, std::memory_order_release);
  }
  return normal;
}

}  // namespace affordance::core
