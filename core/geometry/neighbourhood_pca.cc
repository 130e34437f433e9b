#include "core/geometry/neighbourhood_pca.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace affordance::core {

double NeighbourhoodPca::surface_variation() const {
  const double sum = eigenvalues.sum();
  return sum > 0 ? eigenvalues(0) / sum : 0.0;
}

NeighbourhoodPca AnalyseCovariance(const Eigen::Matrix3d& a) {
  NeighbourhoodPca out;
  if (!a.allFinite()) return out;
  // Eigenvalues m + 2 p cos(phi + 2 pi j / 3) of A = m I + p B, with m = tr(A) / 3,
  // p^2 = |A - m I|_F^2 / 6 and cos(3 phi) = det(B) / 2 (Smith 1961).
  const double m = a.trace() / 3;
  Eigen::Matrix3d k = a;
  k.diagonal().array() -= m;
  const double p2 = (k.diagonal().squaredNorm() +
                     2 * (k(0, 1) * k(0, 1) + k(0, 2) * k(0, 2) + k(1, 2) * k(1, 2))) /
                    6;
  if (!(p2 > 0)) {  // a multiple of the identity: every direction is an eigenvector
    out.eigenvalues.setConstant(std::max(m, 0.0));
    return out;
  }
  const double p = std::sqrt(p2);
  const double half_det = std::clamp((k / p).determinant() / 2, -1.0, 1.0);
  const double phi = std::acos(half_det) / 3;
  constexpr double kThirdTurn = 2.0943951023931957;  // 2 pi / 3
  const double largest = m + 2 * p * std::cos(phi);
  const double smallest = m + 2 * p * std::cos(phi + kThirdTurn);
  const double middle = 3 * m - largest - smallest;
  out.eigenvalues = Eigen::Vector3d(smallest, middle, largest).cwiseMax(0.0);
  if (!(out.eigenvalues(1) > 1e-12 * out.eigenvalues(2))) return out;  // a line or a point
  // The rows of A - lambda_min I span the other two eigenvectors: their cross product is
  // along the wanted one. The longest of the three is the best conditioned.
  Eigen::Matrix3d b = a;
  b.diagonal().array() -= smallest;
  const Eigen::Vector3d crosses[3] = {b.row(0).cross(b.row(1)), b.row(0).cross(b.row(2)),
                                      b.row(1).cross(b.row(2))};
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (crosses[i].squaredNorm() > crosses[best].squaredNorm()) best = i;
  const double norm = crosses[best].norm();
  if (!(norm > 0) || !std::isfinite(norm)) return out;
  out.normal = (crosses[best] / norm).cast<float>();
  return out;
}

NeighbourhoodPca AnalyseNeighbourhood(const Points& points, const std::vector<int>& indices,
                                      const Point& origin) {
  if (indices.size() < 3) return {};
  // Sums of d and d d^T for d = point - origin; covariance = E[d d^T] - E[d] E[d]^T.
  double sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (int i : indices) {
    const Point d = points[static_cast<std::size_t>(i)] - origin;
    const double x = d.x(), y = d.y(), z = d.z();
    sx += x;
    sy += y;
    sz += z;
    xx += x * x;
    xy += x * y;
    xz += x * z;
    yy += y * y;
    yz += y * z;
    zz += z * z;
  }
  const double inv = 1.0 / static_cast<double>(indices.size());
  const double mx = sx * inv, my = sy * inv, mz = sz * inv;
  Eigen::Matrix3d covariance;
  covariance(0, 0) = xx * inv - mx * mx;
  covariance(1, 1) = yy * inv - my * my;
  covariance(2, 2) = zz * inv - mz * mz;
  covariance(0, 1) = covariance(1, 0) = xy * inv - mx * my;
  covariance(0, 2) = covariance(2, 0) = xz * inv - mx * mz;
  covariance(1, 2) = covariance(2, 1) = yz * inv - my * mz;
  return AnalyseCovariance(covariance);
}

}  // namespace affordance::core
