#include "core/registration/rigid_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace affordance::core::registration {

void PointToPointFit::Add(const Eigen::Vector3f& source, const Eigen::Vector3f& target) {
  const Eigen::Vector3d s = source.cast<double>(), t = target.cast<double>();
  sum_s_ += s;
  sum_t_ += t;
  sum_st_ += s * t.transpose();
  ++count_;
}

Eigen::Matrix4f PointToPointFit::Solve() const {
  const double n = count_;
  const Eigen::Vector3d cs = sum_s_ / n, ct = sum_t_ / n;
  const Eigen::Matrix3d h = sum_st_ - n * cs * ct.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  Eigen::Matrix4f out = Eigen::Matrix4f::Identity();
  out.topLeftCorner<3, 3>() = r.cast<float>();
  out.topRightCorner<3, 1>() = (ct - r * cs).cast<float>();
  return out;
}

void PointToPlaneFit::Add(const Eigen::Vector3f& source, const Eigen::Vector3f& target,
                          const Eigen::Vector3f& normal) {
  const Eigen::Vector3d s = source.cast<double>() - pivot_;
  const Eigen::Vector3d t = target.cast<double>() - pivot_;
  const Eigen::Vector3d n = normal.cast<double>();
  Eigen::Matrix<double, 6, 1> row;
  row << s.cross(n), n;
  const double residual = (t - s).dot(n);
  ata_.selfadjointView<Eigen::Upper>().rankUpdate(row);
  atb_ += row * residual;
  ++count_;
}

Eigen::Matrix4f PointToPlaneFit::Solve() const {
  Eigen::Matrix<double, 6, 6> a = ata_.selfadjointView<Eigen::Upper>();
  // Ridge of 1e-6 of the mean diagonal: negligible where the planes constrain the motion,
  // holds still where they do not.
  a.diagonal().array() += 1e-6 * a.trace() / 6.0 + 1e-12;
  const Eigen::Matrix<double, 6, 1> x = a.ldlt().solve(atb_);
  const Eigen::Vector3d w = x.head<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d r = angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                      : Eigen::Matrix3d::Identity();
  // Motion about the pivot: p -> R (p - c) + c + x.
  Eigen::Matrix4f out = Eigen::Matrix4f::Identity();
  out.topLeftCorner<3, 3>() = r.cast<float>();
  out.topRightCorner<3, 1>() = (pivot_ + x.tail<3>() - r * pivot_).cast<float>();
  return out;
}

bool SmallUpdate(const Eigen::Matrix4f& delta, float epsilon) {
  const float cos_angle = 0.5f * (delta.topLeftCorner<3, 3>().trace() - 1.f);
  return delta.topRightCorner<3, 1>().squaredNorm() <= epsilon && cos_angle >= 1.f - epsilon;
}

}  // namespace affordance::core::registration
