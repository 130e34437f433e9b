#include "core/geometry/local_surface.h"

#include <Eigen/Eigenvalues>

namespace affordance::core {

std::vector<LocalSurface> EstimateLocalSurfaces(const KdTree& tree, const Points& at,
                                                int neighbours, const Point& viewpoint) {
  std::vector<LocalSurface> out(at.size());
  std::vector<int> idx;
  std::vector<float> d2;
  const Points& cloud = tree.points();
  for (std::size_t i = 0; i < at.size(); ++i) {
    tree.KNearest(at[i], neighbours, &idx, &d2);
    if (idx.size() < 3) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j : idx) mean += cloud[j].cast<double>();
    mean /= static_cast<double>(idx.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int j : idx) {
      const Eigen::Vector3d d = cloud[j].cast<double>() - mean;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);  // eigenvalues ascending
    const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);
    const double sum = lambda.sum();
    Eigen::Vector3f normal = solver.eigenvectors().col(0).cast<float>();
    if (normal.dot(viewpoint - at[i]) < 0) normal = -normal;
    out[i].normal = normal;
    out[i].surface_variation = sum > 0 ? static_cast<float>(lambda[0] / sum) : 0.f;
  }
  return out;
}

}  // namespace affordance::core
