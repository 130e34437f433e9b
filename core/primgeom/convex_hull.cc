#include "core/primgeom/convex_hull.h"

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/surface/convex_hull.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <mutex>
#include <vector>

namespace affordance::core::primgeom {
namespace {

// The core never logs: PCL's console stays silent (our guards keep Qhull from failing).
void SilencePclConsole() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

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

// 2-D coordinates in the plane orthogonal to `normal`, through the centroid.
double AreaOfProjection(const Points& points, const Eigen::Vector3d& normal) {
  if (points.size() < 3) return 0;
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Point& p : points) centroid += p.cast<double>();
  centroid /= static_cast<double>(points.size());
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
  // pcl::ConvexHull (2-D) derives its projection from points 0, n/2 and n-1: make them a
  // non-degenerate triangle (the two extremes along the major axis and the point farthest from
  // the line through them).
  const Eigen::Vector2d major = solver.eigenvectors().col(1);
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < planar.size(); ++i) {
    if (planar[i].dot(major) < planar[lo].dot(major)) lo = i;
    if (planar[i].dot(major) > planar[hi].dot(major)) hi = i;
  }
  const Eigen::Vector2d chord = planar[hi] - planar[lo];
  std::size_t apex = lo;
  double apex_distance = -1;
  for (std::size_t i = 0; i < planar.size(); ++i) {
    const Eigen::Vector2d d = planar[i] - planar[lo];
    const double distance = std::abs(chord.x() * d.y() - chord.y() * d.x());
    if (distance > apex_distance) apex_distance = distance, apex = i;
  }
  if (lo == hi || apex == lo || apex == hi || !(apex_distance > 0)) return 0;
  std::vector<std::size_t> order;
  order.reserve(planar.size());
  for (std::size_t i = 0; i < planar.size(); ++i) {
    if (i != lo && i != hi && i != apex) order.push_back(i);
  }
  order.insert(order.begin(), lo);
  order.insert(order.begin() + static_cast<std::ptrdiff_t>(planar.size() / 2), apex);
  order.push_back(hi);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(planar.size());
  for (std::size_t i : order) {
    cloud->push_back(
        pcl::PointXYZ(static_cast<float>(planar[i].x()), static_cast<float>(planar[i].y()), 0.f));
  }

  SilencePclConsole();
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setDimension(2);
  hull.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<pcl::Vertices> polygons;
  hull.reconstruct(vertices, polygons);
  if (polygons.empty() || vertices.size() < 3) return 0;
  // Shoelace over the hull polygon (PCL returns its vertices in angular order).
  double twice_area = 0;
  const auto& ring = polygons[0].vertices;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& a = vertices[ring[i]];
    const auto& b = vertices[ring[(i + 1) % ring.size()]];
    twice_area += static_cast<double>(a.x) * b.y - static_cast<double>(b.x) * a.y;
  }
  return 0.5 * std::abs(twice_area);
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
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const Point& p : points) {
    const Eigen::Vector3f d = (p.cast<double>() - frame.centroid).cast<float>();
    cloud->push_back(pcl::PointXYZ(d.x(), d.y(), d.z()));
  }
  SilencePclConsole();
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setDimension(3);
  hull.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<pcl::Vertices> triangles;
  hull.reconstruct(vertices, triangles);
  if (vertices.size() < 4 || triangles.empty()) return measures;
  // Area and volume from the triangles (PCL's own area output makes Qhull print a summary):
  // tetrahedra from an interior point (the vertices' mean) to each triangle.
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (const auto& v : vertices) inside += v.getVector3fMap().cast<double>();
  inside /= static_cast<double>(vertices.size());
  double area = 0, volume = 0;
  for (const auto& t : triangles) {
    if (t.vertices.size() != 3) continue;
    const Eigen::Vector3d a = vertices[t.vertices[0]].getVector3fMap().cast<double>() - inside;
    const Eigen::Vector3d b = vertices[t.vertices[1]].getVector3fMap().cast<double>() - inside;
    const Eigen::Vector3d c = vertices[t.vertices[2]].getVector3fMap().cast<double>() - inside;
    area += 0.5 * (b - a).cross(c - a).norm();
    volume += std::abs(a.dot(b.cross(c))) / 6.0;
  }
  measures.area_m2 = static_cast<float>(area);
  measures.volume_m3 = static_cast<float>(volume);
  return measures;
}

}  // namespace affordance::core::primgeom
