// Plane: 3-point hypothesis, Euclidean distance |n.p + d| (pcl::SampleConsensusModelPlane) or,
// with a normal weight w > 0, |w * angle + (1 - w) * |n.p + d|| with the angle between the point
// normal and the plane normal (pcl::SampleConsensusModelNormalPlane); PCA refinement.
// Coefficients (nx ny nz d), n unit.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/primgeom/shape_model.h"

namespace affordance::core::primgeom {
namespace {

class PlaneModel final : public ShapeModel {
 public:
  explicit PlaneModel(float weight) : weight_(weight) {}
  PrimitiveType type() const override { return PrimitiveType::kPlane; }
  int sample_size() const override { return 3; }

  bool FromSample(const OrientedPoints& cloud, const int* sample,
                  Coefficients* coefficients) const override {
    const Point& p0 = cloud.points[sample[0]];
    const Point n = (cloud.points[sample[1]] - p0).cross(cloud.points[sample[2]] - p0);
    const float norm = n.norm();
    if (!(norm > 1e-12f) || !std::isfinite(norm)) return false;
    const Point unit = n / norm;
    *coefficients = {unit.x(), unit.y(), unit.z(), -unit.dot(p0)};
    return true;
  }

  float Distance(const Coefficients& c, const Point& p, const Point& n) const override {
    const float euclidean = Distance0(c, p);
    if (weight_ <= 0) return euclidean;
    return std::abs(weight_ * LineAngle(n, Point(c[0], c[1], c[2])) + (1 - weight_) * euclidean);
  }

  bool Refine(const OrientedPoints& cloud, const std::vector<int>& inliers,
              Coefficients* coefficients) const override {
    if (inliers.size() < 3) return false;
    const Eigen::Vector3d origin = cloud.points[inliers[0]].cast<double>();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i : inliers) mean += cloud.points[i].cast<double>() - origin;
    mean /= static_cast<double>(inliers.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (int i : inliers) {
      const Eigen::Vector3d d = cloud.points[i].cast<double>() - origin - mean;
      covariance += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    if (solver.info() != Eigen::Success || !(solver.eigenvalues()(1) > 0)) return false;
    Eigen::Vector3d n = solver.eigenvectors().col(0);
    // Keep the hypothesis' orientation so that refinement does not flip the sign.
    const Eigen::Vector3d old((*coefficients)[0], (*coefficients)[1], (*coefficients)[2]);
    if (n.dot(old) < 0) n = -n;
    const double d = -n.dot(origin + mean);
    if (!n.allFinite() || !std::isfinite(d)) return false;
    *coefficients = {static_cast<float>(n.x()), static_cast<float>(n.y()),
                     static_cast<float>(n.z()), static_cast<float>(d)};
    return true;
  }

  int CountInliers(const Coefficients& c, const OrientedPoints& cloud,
                   const std::vector<int>& indices, float threshold, int at_least) const override {
    return CountInliersOf(*this, c, cloud, indices, threshold, at_least);
  }

  bool IsInlier(const Coefficients& c, const Point& p, const Point& n,
                float threshold) const override {
    // |w a + (1 - w) e| >= (1 - w) e since a >= 0: no angle needed when that already fails.
    if ((1 - weight_) * Distance0(c, p) >= threshold) return false;
    return Distance(c, p, n) < threshold;
  }

 private:
  // The Euclidean part of Distance.
  float Distance0(const Coefficients& c, const Point& p) const {
    return std::abs(c[0] * p.x() + c[1] * p.y() + c[2] * p.z() + c[3]);
  }
  float weight_;
};

}  // namespace

std::unique_ptr<ShapeModel> MakePlaneModel(float normal_distance_weight) {
  return std::make_unique<PlaneModel>(normal_distance_weight);
}

}  // namespace affordance::core::primgeom
