#pragma once
// Principal axes of a small point set (a k-nearest or radius neighbourhood), as PCL's normal
// estimation computes them (pcl::computeMeanAndCovarianceMatrix, then pcl::eigen33): the
// covariance in one pass, then its eigenvalues and least-variance axis in closed form (no
// iterative solver). The study's PrimGeom normals (Section 4.2.2) and every other per-point
// normal of the core come from here.
#include <Eigen/Core>
#include <vector>

#include "core/cloud.h"

namespace affordance::core {

struct NeighbourhoodPca {
  // Of the covariance (divided by the point count), ascending, clamped at 0. A double root is
  // exact to ~1e-8 of the largest only (the limit of any closed form, pcl::eigen33 alike).
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  // Unit eigenvector of the smallest eigenvalue, sign unspecified. Zero when it is undefined:
  // fewer than 3 points, points that coincide or lie on one line (eigenvalues(1) <= 1e-12 *
  // eigenvalues(2)), all three eigenvalues equal, or non-finite input.
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  bool has_normal() const { return !normal.isZero(); }
  // lambda_min / (sum of eigenvalues): 0 on a plane, 1/3 for an isotropic blob; 0 if the sum is.
  double surface_variation() const;
};

// PCA of points[indices]. The sums are taken relative to `origin` (any point near them, such as
// the query point of the neighbourhood), which keeps their precision far from the sensor.
NeighbourhoodPca AnalyseNeighbourhood(const Points& points, const std::vector<int>& indices,
                                      const Point& origin);

// The closed-form part: eigenvalues and least-variance axis of a symmetric positive
// semi-definite 3x3 matrix (trigonometric solution of the characteristic cubic; the eigenvector
// as the longest cross product of two rows of covariance - lambda_min * I).
NeighbourhoodPca AnalyseCovariance(const Eigen::Matrix3d& covariance);

}  // namespace affordance::core
