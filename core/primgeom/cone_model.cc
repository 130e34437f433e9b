// Cone: hypothesis from 3 points + normals (as pcl::SampleConsensusModelCone): the apex is the
// intersection of the three tangent planes, the axis the normal of the plane through the unit
// directions apex->p_i (oriented into the cone), the opening half-angle the mean angle between
// those directions and the axis. Distance |w * angle + (1 - w) * euclidean| with the orthogonal
// distance to the nappe and the angle between the point normal and the surface normal.
// Refinement: apex by least squares over all inlier tangent planes, then axis and angle from the
// inlier directions. Coefficients (apex xyz, axis xyz, half-angle rad).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/geometry/neighbourhood_pca.h"
#include "core/primgeom/shape_model.h"

namespace affordance::core::primgeom {
namespace {

// Axis and half-angle from the unit directions apex->p_i: the directions end on a circle whose
// plane is orthogonal to the axis.
bool AxisFromDirections(const std::vector<Eigen::Vector3d>& directions, Eigen::Vector3d* axis,
                        double* half_angle) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& d : directions) mean += d;
  mean /= static_cast<double>(directions.size());
  Eigen::Vector3d a;
  if (directions.size() == 3) {
    a = (directions[1] - directions[0]).cross(directions[2] - directions[0]);
  } else {
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const auto& d : directions) covariance += (d - mean) * (d - mean).transpose();
    const NeighbourhoodPca pca = AnalyseCovariance(covariance);
    if (!pca.has_normal()) return false;
    a = pca.normal.cast<double>();
  }
  const double norm = a.norm();
  if (!(norm > 1e-9) || !std::isfinite(norm)) return false;
  a /= norm;
  if (a.dot(mean) < 0) a = -a;
  double angle = 0;
  for (const auto& d : directions) angle += std::acos(std::clamp(d.dot(a), -1.0, 1.0));
  *axis = a;
  *half_angle = angle / static_cast<double>(directions.size());
  return std::isfinite(*half_angle);
}

Coefficients ToCoefficients(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis,
                            double half_angle) {
  return {static_cast<float>(apex.x()),  static_cast<float>(apex.y()), static_cast<float>(apex.z()),
          static_cast<float>(axis.x()),  static_cast<float>(axis.y()), static_cast<float>(axis.z()),
          static_cast<float>(half_angle)};
}

bool ApexAndAxis(const OrientedPoints& cloud, const int* indices, std::size_t count,
                 const Eigen::Vector3d& origin, Coefficients* coefficients) {
  // Apex x: n_i . (x - p_i) = 0 for every tangent plane, in least squares.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector3d n = cloud.normals[indices[k]].cast<double>();
    const Eigen::Vector3d p = cloud.points[indices[k]].cast<double>() - origin;
    ata += n * n.transpose();
    atb += n * n.dot(p);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(ata);  // closed form: this runs for every hypothesis
  if (solver.info() != Eigen::Success) return false;
  const Eigen::Vector3d ev = solver.eigenvalues();
  if (!(ev(0) > 1e-6 * ev(2))) return false;  // normals (nearly) coplanar: cylinder or plane
  const Eigen::Vector3d apex =
      solver.eigenvectors() * (solver.eigenvectors().transpose() * atb).cwiseQuotient(ev);
  std::vector<Eigen::Vector3d> directions;
  directions.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector3d d = cloud.points[indices[k]].cast<double>() - origin - apex;
    const double norm = d.norm();
    if (!(norm > 1e-9)) return false;
    directions.push_back(d / norm);
  }
  Eigen::Vector3d axis;
  double half_angle = 0;
  if (!AxisFromDirections(directions, &axis, &half_angle)) return false;
  if (!(half_angle > 0 && half_angle < 1.5707963267948966)) return false;
  *coefficients = ToCoefficients(apex + origin, axis, half_angle);
  return apex.allFinite();
}

class ConeModel final : public ModelWithInlierTest<ConeModel> {
 public:
  explicit ConeModel(float weight) : ModelWithInlierTest(weight) {}
  PrimitiveType type() const override { return PrimitiveType::kCone; }
  int sample_size() const override { return 3; }

  bool FromSample(const OrientedPoints& cloud, const int* sample,
                  Coefficients* coefficients) const override {
    return ApexAndAxis(cloud, sample, 3, cloud.points[sample[0]].cast<double>(), coefficients);
  }

  class InlierTest : public GatedInlierTest<InlierTest> {
   public:
    InlierTest(const Coefficients& c, float weight, float threshold)
        : GatedInlierTest(weight, threshold),
          apex_(c[0], c[1], c[2]),
          axis_(c[3], c[4], c[5]),
          cos_(std::cos(c[6])),
          sin_(std::sin(c[6])) {}
    // Orthogonal distance to the nappe; behind the apex the apex is the nearest surface point.
    template <class T>
    EIGEN_ALWAYS_INLINE T Euclidean(const T& x, const T& y, const T& z) const {
      const Offset<T> o = OffsetOf(x, y, z);
      const T along = o.h * cos_ + o.rho * sin_;
      return Select(along >= 0.f, T(Abs(T(o.rho * cos_ - o.h * sin_))),
                    T(Sqrt(T(o.vx * o.vx + o.vy * o.vy + o.vz * o.vz))));
    }
    // The surface normal at the point's radial direction r / |r| is (r / |r|) cos - axis sin.
    template <class T>
    EIGEN_ALWAYS_INLINE T Combined(const T& x, const T& y, const T& z, const T& nx, const T& ny,
                                   const T& nz, const T& euclidean) const {
      if (weight_ <= 0) return euclidean;
      const Offset<T> o = OffsetOf(x, y, z);
      const T cosine = (nx * o.rx + ny * o.ry + nz * o.rz) * cos_ / o.rho -
                       (nx * axis_.x() + ny * axis_.y() + nz * axis_.z()) * sin_;
      return Select(o.rho > 0.f, Weighted(LineAngleOfCosine(cosine), euclidean), euclidean);
    }

   private:
    // The point relative to the apex: v, its height h along the axis, its radial part r and
    // |r|.
    template <class T>
    struct Offset {
      T vx, vy, vz, h, rx, ry, rz, rho;
    };
    template <class T>
    EIGEN_ALWAYS_INLINE Offset<T> OffsetOf(const T& x, const T& y, const T& z) const {
      Offset<T> o;
      o.vx = x - apex_.x(), o.vy = y - apex_.y(), o.vz = z - apex_.z();
      o.h = axis_.x() * o.vx + axis_.y() * o.vy + axis_.z() * o.vz;
      o.rx = o.vx - axis_.x() * o.h, o.ry = o.vy - axis_.y() * o.h, o.rz = o.vz - axis_.z() * o.h;
      o.rho = Sqrt(T(o.rx * o.rx + o.ry * o.ry + o.rz * o.rz));
      return o;
    }
    Point apex_, axis_;
    float cos_, sin_;
  };

  bool Refine(const OrientedPoints& cloud, const std::vector<int>& inliers,
              Coefficients* coefficients) const override {
    if (inliers.size() < 6) return false;
    const Eigen::Vector3d origin((*coefficients)[0], (*coefficients)[1], (*coefficients)[2]);
    Coefficients refined;
    if (!ApexAndAxis(cloud, inliers.data(), inliers.size(), origin, &refined)) return false;
    *coefficients = refined;
    return true;
  }
};

}  // namespace

std::unique_ptr<ShapeModel> MakeConeModel(float normal_distance_weight) {
  return std::make_unique<ConeModel>(normal_distance_weight);
}

}  // namespace affordance::core::primgeom
