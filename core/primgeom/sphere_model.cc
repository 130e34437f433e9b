// Sphere: 4-point circumsphere hypothesis (as pcl::SampleConsensusModelSphere), distance
// |‖p - c‖ - r|, optionally combined with the normal deviation from the radial direction (as
// pcl::SampleConsensusModelNormalSphere); refinement by the algebraic least-squares fit
// x² + y² + z² + a x + b y + c z + d = 0 on the inliers. Coefficients (cx cy cz r).
#include <Eigen/Dense>
#include <cmath>

#include "core/primgeom/shape_model.h"

namespace affordance::core::primgeom {
namespace {

class SphereModel final : public ModelWithInlierTest<SphereModel> {
 public:
  explicit SphereModel(float weight) : ModelWithInlierTest(weight) {}
  PrimitiveType type() const override { return PrimitiveType::kSphere; }
  int sample_size() const override { return 4; }

  bool FromSample(const OrientedPoints& cloud, const int* sample,
                  Coefficients* coefficients) const override {
    // Centre c solves 2 (p_i - p_0) . c = |p_i|² - |p_0|², i = 1..3; work relative to p_0.
    const Eigen::Vector3d p0 = cloud.points[sample[0]].cast<double>();
    Eigen::Matrix3d a;
    Eigen::Vector3d b;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d d = cloud.points[sample[i + 1]].cast<double>() - p0;
      a.row(i) = 2.0 * d.transpose();
      b(i) = d.squaredNorm();
    }
    const double det = a.determinant();
    const double scale = a.row(0).norm() * a.row(1).norm() * a.row(2).norm();
    if (!(std::abs(det) > 1e-9 * scale) || !std::isfinite(det)) return false;
    const Eigen::Vector3d centre = a.partialPivLu().solve(b);
    const double radius = centre.norm();
    if (!std::isfinite(radius) || radius <= 0) return false;
    const Eigen::Vector3d c = centre + p0;
    *coefficients = {static_cast<float>(c.x()), static_cast<float>(c.y()),
                     static_cast<float>(c.z()), static_cast<float>(radius)};
    return true;
  }

  float Distance(const Coefficients& c, const Point& p, const Point& n) const override {
    const Point radial = p - Point(c[0], c[1], c[2]);
    const float r = radial.norm();
    const float euclidean = std::abs(r - c[3]);
    if (weight_ <= 0 || !(r > 0)) return euclidean;
    return std::abs(weight_ * LineAngle(n, radial / r) + (1 - weight_) * euclidean);
  }

  // Distance(...) < threshold: Euclidean(...) gates, since |w a + (1 - w) e| >= (1 - w) e for
  // a >= 0; Accept finishes with the normal's angle where the gate passes.
  class InlierTest : public GatedInlierTest<InlierTest> {
   public:
    InlierTest(const Coefficients& c, float weight, float threshold)
        : GatedInlierTest(weight, threshold), centre_(c[0], c[1], c[2]), radius_(c[3]) {}
    template <class T>
    T Euclidean(const T& x, const T& y, const T& z) const {
      const T dx = x - centre_.x(), dy = y - centre_.y(), dz = z - centre_.z();
      return Abs(T(Sqrt(T(dx * dx + dy * dy + dz * dz)) - radius_));
    }
    bool Accept(const Point& p, const Point& n, float euclidean) const {
      const Point radial = p - centre_;
      const float r = radial.norm();
      if (weight_ <= 0 || !(r > 0)) return euclidean < threshold_;
      return std::abs(weight_ * LineAngle(n, radial / r) + (1 - weight_) * euclidean) < threshold_;
    }

   private:
    Point centre_;
    float radius_;
  };

  bool Refine(const OrientedPoints& cloud, const std::vector<int>& inliers,
              Coefficients* coefficients) const override {
    if (inliers.size() < 4) return false;
    // Relative to the current centre for conditioning: |q|² + a.q + d = 0, q = p - origin.
    const Eigen::Vector3d origin((*coefficients)[0], (*coefficients)[1], (*coefficients)[2]);
    Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
    Eigen::Vector4d atb = Eigen::Vector4d::Zero();
    for (int i : inliers) {
      const Eigen::Vector3d q = cloud.points[i].cast<double>() - origin;
      const Eigen::Vector4d row(q.x(), q.y(), q.z(), 1.0);
      ata += row * row.transpose();
      atb -= row * q.squaredNorm();
    }
    Eigen::LDLT<Eigen::Matrix4d> ldlt(ata);
    if (ldlt.info() != Eigen::Success) return false;
    const Eigen::Vector4d x = ldlt.solve(atb);
    const Eigen::Vector3d centre = -0.5 * x.head<3>();
    const double r2 = centre.squaredNorm() - x(3);
    if (!x.allFinite() || !(r2 > 0)) return false;
    const Eigen::Vector3d c = centre + origin;
    *coefficients = {static_cast<float>(c.x()), static_cast<float>(c.y()),
                     static_cast<float>(c.z()), static_cast<float>(std::sqrt(r2))};
    return true;
  }
};

}  // namespace

std::unique_ptr<ShapeModel> MakeSphereModel(float normal_distance_weight) {
  return std::make_unique<SphereModel>(normal_distance_weight);
}

}  // namespace affordance::core::primgeom
