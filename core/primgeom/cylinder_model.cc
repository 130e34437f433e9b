// Cylinder: hypothesis from 2 points + normals (as pcl::SampleConsensusModelCylinder): the axis
// direction is n1 x n2, the axis passes through the closest points of the two normal lines and
// the radius is the mean distance of p1, p2 to it. Distance |w * angle + (1 - w) * euclidean| with
// the angle between the point normal and the radial direction (pcl::SACSegmentationFromNormals).
// Refinement: axis = least-variance direction of the inlier normals (they are orthogonal to
// it), then an algebraic circle fit of the inliers projected on the orthogonal plane.
// Coefficients (px py pz dx dy dz r), (p) the axis point nearest the inliers' centroid.
#include <Eigen/Dense>
#include <cmath>

#include "core/primgeom/shape_model.h"

namespace affordance::core::primgeom {
namespace {

class CylinderModel final : public ModelWithInlierTest<CylinderModel> {
 public:
  explicit CylinderModel(float weight) : ModelWithInlierTest(weight) {}
  PrimitiveType type() const override { return PrimitiveType::kCylinder; }
  int sample_size() const override { return 2; }

  bool FromSample(const OrientedPoints& cloud, const int* sample,
                  Coefficients* coefficients) const override {
    const Eigen::Vector3d p1 = cloud.points[sample[0]].cast<double>();
    const Eigen::Vector3d p2 = cloud.points[sample[1]].cast<double>();
    const Eigen::Vector3d n1 = cloud.normals[sample[0]].cast<double>();
    const Eigen::Vector3d n2 = cloud.normals[sample[1]].cast<double>();
    Eigen::Vector3d axis = n1.cross(n2);
    const double sine = axis.norm();
    if (!(sine > 1e-3)) return false;  // parallel normals: no unique axis
    axis /= sine;
    // Closest points of the lines p1 + t n1 and p2 + s n2.
    const Eigen::Vector3d w = p1 - p2;
    const double b = n1.dot(n2), d = n1.dot(w), e = n2.dot(w);
    const double denominator = 1.0 - b * b;
    const double t = (b * e - d) / denominator;
    const double s = (e - b * d) / denominator;
    const Eigen::Vector3d centre = 0.5 * ((p1 + t * n1) + (p2 + s * n2));
    const double r1 = (p1 - centre - axis * axis.dot(p1 - centre)).norm();
    const double r2 = (p2 - centre - axis * axis.dot(p2 - centre)).norm();
    const double radius = 0.5 * (r1 + r2);
    if (!centre.allFinite() || !std::isfinite(radius) || !(radius > 0)) return false;
    const Eigen::Vector3d mid = 0.5 * (p1 + p2);
    const Eigen::Vector3d on_axis = centre + axis * axis.dot(mid - centre);
    *coefficients = {static_cast<float>(on_axis.x()), static_cast<float>(on_axis.y()),
                     static_cast<float>(on_axis.z()), static_cast<float>(axis.x()),
                     static_cast<float>(axis.y()),    static_cast<float>(axis.z()),
                     static_cast<float>(radius)};
    return true;
  }

  class InlierTest : public GatedInlierTest<InlierTest> {
   public:
    InlierTest(const Coefficients& c, float weight, float threshold)
        : GatedInlierTest(weight, threshold),
          point_(c[0], c[1], c[2]),
          axis_(c[3], c[4], c[5]),
          radius_(c[6]) {}
    template <class T>
    EIGEN_ALWAYS_INLINE T Euclidean(const T& x, const T& y, const T& z) const {
      const Offset<T> r = RadialOffset(x, y, z);
      return Abs(T(Sqrt(T(r.x * r.x + r.y * r.y + r.z * r.z)) - radius_));
    }
    // The surface normal is the radial direction r / |r|.
    template <class T>
    EIGEN_ALWAYS_INLINE T Combined(const T& x, const T& y, const T& z, const T& nx, const T& ny,
                                   const T& nz, const T& euclidean) const {
      if (weight_ <= 0) return euclidean;
      const Offset<T> r = RadialOffset(x, y, z);
      const T rho = Sqrt(T(r.x * r.x + r.y * r.y + r.z * r.z));
      const T cosine = (nx * r.x + ny * r.y + nz * r.z) / rho;
      return Select(rho > 0.f, Weighted(LineAngleOfCosine(cosine), euclidean), euclidean);
    }

   private:
    template <class T>
    struct Offset {
      T x, y, z;
    };
    // The point's offset from the axis, orthogonal to it.
    template <class T>
    EIGEN_ALWAYS_INLINE Offset<T> RadialOffset(const T& x, const T& y, const T& z) const {
      const T vx = x - point_.x(), vy = y - point_.y(), vz = z - point_.z();
      const T h = axis_.x() * vx + axis_.y() * vy + axis_.z() * vz;
      return {vx - axis_.x() * h, vy - axis_.y() * h, vz - axis_.z() * h};
    }
    Point point_, axis_;
    float radius_;
  };

  bool Refine(const OrientedPoints& cloud, const std::vector<int>& inliers,
              Coefficients* coefficients) const override {
    if (inliers.size() < 5) return false;
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (int i : inliers) {
      const Eigen::Vector3d n = cloud.normals[i].cast<double>();
      scatter += n * n.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
    if (solver.info() != Eigen::Success) return false;
    Eigen::Vector3d axis = solver.eigenvectors().col(0);
    const Eigen::Vector3d old((*coefficients)[3], (*coefficients)[4], (*coefficients)[5]);
    if (axis.dot(old) < 0) axis = -axis;
    // Orthonormal basis (u, v) of the plane orthogonal to the axis.
    const Eigen::Vector3d u = axis.unitOrthogonal();
    const Eigen::Vector3d v = axis.cross(u);
    const Eigen::Vector3d origin((*coefficients)[0], (*coefficients)[1], (*coefficients)[2]);
    // Kasa circle fit: x² + y² + a x + b y + c = 0.
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i : inliers) {
      const Eigen::Vector3d q = cloud.points[i].cast<double>() - origin;
      mean += q;
      const Eigen::Vector3d row(q.dot(u), q.dot(v), 1.0);
      ata += row * row.transpose();
      atb -= row * (row(0) * row(0) + row(1) * row(1));
    }
    mean /= static_cast<double>(inliers.size());
    Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
    if (ldlt.info() != Eigen::Success) return false;
    const Eigen::Vector3d x = ldlt.solve(atb);
    const double cu = -0.5 * x(0), cv = -0.5 * x(1);
    const double r2 = cu * cu + cv * cv - x(2);
    if (!x.allFinite() || !(r2 > 0)) return false;
    const Eigen::Vector3d centre = origin + cu * u + cv * v + axis * axis.dot(mean);
    *coefficients = {static_cast<float>(centre.x()),   static_cast<float>(centre.y()),
                     static_cast<float>(centre.z()),   static_cast<float>(axis.x()),
                     static_cast<float>(axis.y()),     static_cast<float>(axis.z()),
                     static_cast<float>(std::sqrt(r2))};
    return true;
  }
};

}  // namespace

std::unique_ptr<ShapeModel> MakeCylinderModel(float normal_distance_weight) {
  return std::make_unique<CylinderModel>(normal_distance_weight);
}

}  // namespace affordance::core::primgeom
