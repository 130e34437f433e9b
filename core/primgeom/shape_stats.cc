#include "core/primgeom/shape_stats.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>

namespace affordance::core::primgeom {

ShapeStats ComputeShapeStats(const Points& points) {
  ShapeStats stats;
  if (points.empty()) return stats;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Point& p : points) centroid += p.cast<double>();
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Point& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - centroid;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Matrix3d axes =
      solver.info() == Eigen::Success ? solver.eigenvectors() : Eigen::Matrix3d::Identity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Point& p : points) {
    const Eigen::Vector3d q = axes.transpose() * (p.cast<double>() - centroid);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  Eigen::Vector3d extent = hi - lo;
  std::sort(extent.data(), extent.data() + 3, std::greater<double>());
  stats.centroid = centroid.cast<float>();
  stats.extent = extent.cast<float>();
  return stats;
}

}  // namespace affordance::core::primgeom
