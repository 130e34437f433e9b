#pragma once
// Least-squares rigid motions for one ICP iteration, from accumulated correspondences.
// Internal to core/registration (not part of the public API).
#include <Eigen/Core>

namespace affordance::core::registration {

// Point-to-point: closed form of Arun/Umeyama over pairs (s_i, t_i) minimising
// sum |R s_i + x - t_i|^2 (the study's ICP error, Section 4.2.1).
class PointToPointFit {
 public:
  void Add(const Eigen::Vector3f& source, const Eigen::Vector3f& target);
  int count() const { return count_; }
  // Needs count() >= 3; H = U S V^T, R = V diag(1, 1, det(V U^T)) U^T, x = c_t - R c_s.
  Eigen::Matrix4f Solve() const;

 private:
  Eigen::Vector3d sum_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_t_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_st_ = Eigen::Matrix3d::Zero();  // sum of s t^T
  int count_ = 0;
};

// Point-to-plane (Chen & Medioni): minimises sum ((R s_i + x - t_i) . n_i)^2 linearised in the
// small rotation w (R ~ I + [w]x): residual (s x n).w + n.x + (s - t).n, a 6x6 normal system.
// Points are taken relative to `pivot` (the source centroid) to keep the system well conditioned.
class PointToPlaneFit {
 public:
  explicit PointToPlaneFit(const Eigen::Vector3f& pivot) : pivot_(pivot.cast<double>()) {}
  void Add(const Eigen::Vector3f& source, const Eigen::Vector3f& target,
           const Eigen::Vector3f& normal);
  int count() const { return count_; }
  // The rigid motion (exact rotation of the solved w); a small ridge term keeps directions the
  // planes do not constrain (sliding along a flat face) from moving. Needs count() >= 6.
  Eigen::Matrix4f Solve() const;

 private:
  Eigen::Vector3d pivot_;
  Eigen::Matrix<double, 6, 6> ata_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb_ = Eigen::Matrix<double, 6, 1>::Zero();
  int count_ = 0;
};

// True when one update is as small as PCL's transformation epsilon: squared translation <= eps
// and cos(rotation angle) >= 1 - eps.
bool SmallUpdate(const Eigen::Matrix4f& delta, float epsilon);

}  // namespace affordance::core::registration
