#include "core/primgeom/convex_hull.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <utility>
#include <vector>

#include "core/primgeom/hull_2d.h"
#include "core/primgeom/hull_3d.h"

namespace affordance::core::primgeom {
namespace {

struct Frame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: ascending variance
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();
};

Frame PrincipalFrame(const Points& points) {
  Frame frame;
  for (const Point& p : points) frame.centroid += p.cast<double>();
  frame.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Point& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - frame.centroid;
    covariance += d * d.transpose();
  }
  covariance /= static_cast<double>(points.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() == Eigen::Success) {
    frame.axes = solver.eigenvectors();
    frame.variances = solver.eigenvalues().cwiseMax(0.0);
  }
  return frame;
}

// Thickness test on standard deviations: at least 0.1 mm and 1/1000 of the largest spread
// (PCL's own 2-D/3-D decision uses a variance ratio of 1e-3).
bool Spans(double variance, double largest_variance) {
  return std::isfinite(variance) && variance > 1e-8 && variance > 1e-6 * largest_variance;
}

// Hull area of the 2-D coordinates in the plane orthogonal to `normal`, through the centroid
// (our exact monotone chain, hull_2d.h).
double AreaOfProjection(const Points& points, const Eigen::Vector3d& normal) {
  if (points.size() < 3) return 0;
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Point& p : points) centroid += p.cast<double>();
  centroid /= static_cast<double>(points.size());
  if (!centroid.allFinite()) return 0;  // a non-finite point: no hull
  std::vector<Eigen::Vector2d> planar;
  planar.reserve(points.size());
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const Point& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - centroid;
    planar.emplace_back(d.dot(u), d.dot(v));
    covariance += planar.back() * planar.back().transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance / points.size());
  if (solver.info() != Eigen::Success) return 0;
  if (!Spans(solver.eigenvalues()(0), solver.eigenvalues()(1))) return 0;  // collinear
  return PolygonArea(ConvexHull2D(std::move(planar)));
}

}  // namespace

float PlanarHullArea(const Points& points, const Point& normal) {
  if (points.size() < 3 || !(normal.norm() > 0)) return 0;
  return static_cast<float>(AreaOfProjection(points, normal.cast<double>()));
}

HullMeasures ConvexHull3D(const Points& points) {
  HullMeasures measures;
  if (points.size() < 3) return measures;
  const Frame frame = PrincipalFrame(points);
  const double largest = frame.variances(2);
  if (!Spans(frame.variances(1), largest)) return measures;  // collinear or a single point
  if (points.size() < 4 || !Spans(frame.variances(0), largest)) {
    measures.area_m2 = static_cast<float>(2 * AreaOfProjection(points, frame.axes.col(0)));
    return measures;
  }
  std::vector<Eigen::Vector3d> centred;
  centred.reserve(points.size());
  for (const Point& p : points) centred.push_back(p.cast<double>() - frame.centroid);
  const Hull3DMeasures hull = ConvexHull3DMeasures(centred);
  if (!hull.ok) return measures;
  const double area = hull.area, volume = hull.volume;
  measures.area_m2 = static_cast<float>(area);
  measures.volume_m3 = static_cast<float>(volume);
  return measures;
}

}  // namespace affordance::core::primgeom
