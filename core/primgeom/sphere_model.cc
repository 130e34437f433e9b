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

  class InlierTest : public GatedInlierTest<InlierTest> {
   public:
    InlierTest(const Coefficients& c, float weight, float threshold)
        : GatedInlierTest(weight, threshold), centre_(c[0], c[1], c[2]), radius_(c[3]) {}
    template <class T>
    EIGEN_ALWAYS_INLINE T Euclidean(const T& x, const T& y, const T& z) const {
      const T dx = x - centre_.x(), dy = y - centre_.y(), dz = z - centre_.z();
      return Abs(T(Sqrt(T(dx * dx + dy * dy + dz * dz)) - radius_));
    }
    // The surface normal is the direction from the centre.
    template <class T>
    EIGEN_ALWAYS_INLINE T Combined(const T& x, const T& y, const T& z, const T& nx, const T& ny,
                                   const T& nz, const T& euclidean) const {
      if (weight_ <= 0) return euclidean;
      const T dx = x - centre_.x(), dy = y - centre_.y(), dz = z - centre_.z();
      const T r = Sqrt(T(dx * dx + dy * dy + dz * dz));
      const T cosine = (nx * dx + ny * dy + nz * dz) / r;
      return Select(r > 0.f, Weighted(LineAngleOfCosine(cosine), euclidean), euclidean);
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
    Eigen::Vector3d centre = -0.5 * x.head<3>();
    const double r2 = centre.squaredNorm() - x(3);
    if (!x.allFinite() || !(r2 > 0)) return false;
    double radius = std::sqrt(r2);
    RefineGeometrically(cloud, inliers, origin, &centre, &radius);
    const Eigen::Vector3d c = centre + origin;
    if (!c.allFinite() || !std::isfinite(radius) || !(radius > 0)) return false;
    *coefficients = {static_cast<float>(c.x()), static_cast<float>(c.y()),
                     static_cast<float>(c.z()), static_cast<float>(radius)};
    return true;
  }

 private:
  // From the algebraic fit to the geometric one: Levenberg-Marquardt on sum (|q - c| - r)^2
  // over the inliers (q relative to origin), the objective of PCL's sphere refinement
  // (pcl::SampleConsensusModelSphere::optimizeModelCoefficients). The algebraic fit alone
  // weighs far points more and drifts on shallow caps; this keeps its answer when no step helps.
  static void RefineGeometrically(const OrientedPoints& cloud, const std::vector<int>& inliers,
                                  const Eigen::Vector3d& origin, Eigen::Vector3d* centre,
                                  double* radius) {
    constexpr int kMaxPasses = 8;
    // Offsets from the origin, packed in float blocks (padding weighs 0): each pass runs
    // vectorised with one accumulator block per sum, reduced in double at the end.
    using Block = PackedPoints::Block;
    constexpr int kBlock = PackedPoints::kBlock;
    const std::size_t padded = (inliers.size() + kBlock - 1) / kBlock * kBlock;
    std::vector<float> qx(padded, 0.f), qy(padded, 0.f), qz(padded, 0.f), weight(padded, 0.f);
    for (std::size_t k = 0; k < inliers.size(); ++k) {
      const Eigen::Vector3d d = cloud.points[inliers[k]].cast<double>() - origin;
      qx[k] = static_cast<float>(d.x());
      qy[k] = static_cast<float>(d.y());
      qz[k] = static_cast<float>(d.z());
      weight[k] = 1.f;
    }
    // One pass at (c, r): the cost sum f^2 and the normal equations J^T J, J^T f of
    // f = |q - c| - r, j = -(u, 1) with u = (q - c) / |q - c|.
    struct Linearisation {
      double cost = 0;
      Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
      Eigen::Vector4d jtf = Eigen::Vector4d::Zero();
    };
    auto linearise = [&](const Eigen::Vector3d& c, double r) {
      enum { kCost, kXX, kXY, kXZ, kYY, kYZ, kZZ, kX, kY, kZ, kCount, kFX, kFY, kFZ, kF, kSums };
      Block sums[kSums];
      for (Block& b : sums) b.setZero();
      const float cx = static_cast<float>(c.x()), cy = static_cast<float>(c.y()),
                  cz = static_cast<float>(c.z()), rf = static_cast<float>(r);
      for (std::size_t begin = 0; begin < padded; begin += kBlock) {
        const Block dx = Block::Map(&qx[begin]) - cx, dy = Block::Map(&qy[begin]) - cy,
                    dz = Block::Map(&qz[begin]) - cz;
        const Block distance = (dx * dx + dy * dy + dz * dz).sqrt();
        const Block w = (distance > 0.f).select(Block::Map(&weight[begin]), 0.f);
        const Block f = (distance - rf) * Block::Map(&weight[begin]);
        const Block inv = w / distance.max(1e-30f);
        const Block ux = dx * inv, uy = dy * inv, uz = dz * inv;
        sums[kCost] += f * f;
        sums[kXX] += ux * ux, sums[kXY] += ux * uy, sums[kXZ] += ux * uz;
        sums[kYY] += uy * uy, sums[kYZ] += uy * uz, sums[kZZ] += uz * uz;
        sums[kX] += ux, sums[kY] += uy, sums[kZ] += uz, sums[kCount] += w;
        sums[kFX] += ux * f, sums[kFY] += uy * f, sums[kFZ] += uz * f, sums[kF] += w * f;
      }
      double total[kSums];
      for (int k = 0; k < kSums; ++k) total[k] = sums[k].cast<double>().sum();
      Linearisation l;
      l.cost = total[kCost];
      l.jtj << total[kXX], total[kXY], total[kXZ], total[kX], total[kXY], total[kYY], total[kYZ],
          total[kY], total[kXZ], total[kYZ], total[kZZ], total[kZ], total[kX], total[kY], total[kZ],
          total[kCount];
      l.jtf = -Eigen::Vector4d(total[kFX], total[kFY], total[kFZ], total[kF]);
      return l;
    };
    Linearisation at = linearise(*centre, *radius);
    double damping = 1e-3;
    for (int pass = 1; pass < kMaxPasses && at.cost > 0; ++pass) {
      Eigen::Matrix4d a = at.jtj;
      a.diagonal() *= 1 + damping;
      const Eigen::Vector4d delta = a.ldlt().solve(-at.jtf);
      const Eigen::Vector3d c = *centre + delta.head<3>();
      const double r = *radius + delta(3);
      if (!delta.allFinite() || !(r > 0)) return;
      Linearisation next = linearise(c, r);
      if (!(next.cost < at.cost)) {  // rejected: a shorter, more gradient-like step
        damping *= 10;
        continue;
      }
      const bool converged = at.cost - next.cost <= 1e-5 * at.cost;  // float sums
      *centre = c;
      *radius = r;
      at = std::move(next);
      damping *= 0.1;
      if (converged) return;
    }
  }
};

}  // namespace

std::unique_ptr<ShapeModel> MakeSphereModel(float normal_distance_weight) {
  return std::make_unique<SphereModel>(normal_distance_weight);
}

}  // namespace affordance::core::primgeom
