// Plane: 3-point hypothesis, Euclidean distance |n.p + d| (pcl::SampleConsensusModelPlane) or,
// with a normal weight w > 0, |w * angle + (1 - w) * |n.p + d|| with the angle between the point
// normal and the plane normal (pcl::SampleConsensusModelNormalPlane); PCA refinement.
// Coefficients (nx ny nz d), n unit.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/primgeom/shape_model.h"

namespace affordance::core::primgeom {
namespace {

class PlaneModel final : public ModelWithInlierTest<PlaneModel> {
 public:
  explicit PlaneModel(float weight) : ModelWithInlierTest(weight) {}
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

  class InlierTest : public GatedInlierTest<InlierTest> {
   public:
    InlierTest(const Coefficients& c, float weight, float threshold)
        : GatedInlierTest(weight, threshold), normal_(c[0], c[1], c[2]), offset_(c[3]) {}
    template <class T>
    EIGEN_ALWAYS_INLINE T Euclidean(const T& x, const T& y, const T& z) const {
      return Abs(T(normal_.x() * x + normal_.y() * y + normal_.z() * z + offset_));
    }
    template <class T>
    EIGEN_ALWAYS_INLINE T Combined(const T&, const T&, const T&, const T& nx, const T& ny,
                                   const T& nz, const T& euclidean) const {
      if (weight_ <= 0) return euclidean;
      const T cosine = nx * normal_.x() + ny * normal_.y() + nz * normal_.z();
      return Weighted(LineAngleOfCosine(cosine), euclidean);
    }

   private:
    Point normal_;
    float offset_;
  };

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
};

}  // namespace

std::unique_ptr<ShapeModel> MakePlaneModel(float normal_distance_weight) {
  return std::make_unique<PlaneModel>(normal_distance_weight);
}

}  // namespace affordance::core::primgeom
