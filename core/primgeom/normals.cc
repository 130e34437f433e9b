#include "core/primgeom/normals.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace affordance::core::primgeom {
namespace {

Point TowardsViewpoint(const Point& p, const Point& viewpoint) {
  const Point v = viewpoint - p;
  const float norm = v.norm();
  return norm > 0 && std::isfinite(norm) ? Point(v / norm) : Point::UnitZ();
}

}  // namespace

Points EstimateNormals(const KdTree& tree, int k, const Point& viewpoint) {
  const Points& points = tree.points();
  Points normals(points.size());
  std::vector<int> neighbours;
  std::vector<float> squared_distances;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    Point normal = TowardsViewpoint(p, viewpoint);
    tree.KNearest(p, k, &neighbours, &squared_distances);
    if (neighbours.size() >= 3) {
      // Centre on the query point first: keeps precision for far-away clouds.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int j : neighbours) mean += (points[j] - p).cast<double>();
      mean /= static_cast<double>(neighbours.size());
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (int j : neighbours) {
        const Eigen::Vector3d d = (points[j] - p).cast<double>() - mean;
        covariance += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(covariance);  // closed form for 3x3, as pcl::eigen33
      if (solver.info() == Eigen::Success && solver.eigenvalues()(1) > 0) {
        const Point candidate = solver.eigenvectors().col(0).cast<float>();
        if (candidate.allFinite()) normal = candidate.normalized();
      }
    }
    if (normal.dot(viewpoint - p) < 0) normal = -normal;
    normals[i] = normal;
  }
  return normals;
}

}  // namespace affordance::core::primgeom
