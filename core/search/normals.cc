// KdTree::Normal(): the surface normal at one point by PCA over its k nearest neighbours,
// computed on first use and cached per point (the target side of point-to-plane ICP).
#include <Eigen/Eigenvalues>
#include <vector>

#include "core/search/kdtree.h"

namespace affordance::core {
namespace {

constexpr std::uint8_t kEmpty = 0, kWriting = 1, kReady = 2;

// Least-variance axis of the neighbourhood (the eigenvector of the smallest eigenvalue of its
// covariance); zero for fewer than 3 neighbours.
Eigen::Vector3f PcaNormal(const Points& points, const std::vector<int>& neighbours) {
  if (neighbours.size() < 3) return Eigen::Vector3f::Zero();
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (int i : neighbours) mean += points[i];
  mean /= static_cast<float>(neighbours.size());
  Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();
  for (int i : neighbours) {
    const Eigen::Vector3f d = points[i] - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver;
  solver.computeDirect(covariance);  // eigenvalues ascending
  Eigen::Vector3f normal = solver.eigenvectors().col(0);
  const float norm = normal.norm();
  return norm > 0 ? Eigen::Vector3f(normal / norm) : Eigen::Vector3f::Zero();
}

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
  const Eigen::Vector3f normal = PcaNormal(points_, neighbours);
  std::uint8_t expected = kEmpty;
  if (state.compare_exchange_strong(expected, kWriting, std::memory_order_acquire)) {
    cache.normals[index] = normal;
    state.store(kReady, std::memory_order_release);
  }
  return normal;
}

}  // namespace affordance::core
