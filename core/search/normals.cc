// KdTree::normals(): per-point surface normals by PCA over the k nearest neighbours, computed
// once per tree (the target side of point-to-plane ICP).
#include <Eigen/Eigenvalues>
#include <vector>

#include "core/search/kdtree.h"

namespace affordance::core {
namespace {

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

const std::vector<Eigen::Vector3f>& KdTree::normals() const {
  static const std::vector<Eigen::Vector3f> kNone;
  if (!normal_cache_) return kNone;  // a moved-from tree
  std::call_once(normal_cache_->once, [this] {
    std::vector<Eigen::Vector3f>& out = normal_cache_->normals;
    out.resize(points_.size());
    std::vector<int> neighbours;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      KNearest(points_[i], kNormalNeighbours, &neighbours, nullptr);
      out[i] = PcaNormal(points_, neighbours);
    }
  });
  return normal_cache_->normals;
}

}  // namespace affordance::core
