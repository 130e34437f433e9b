#pragma once
// Exact 2-D convex hull (Andrew's monotone chain, doubles) and polygon area. Replaces Qhull's
// 2-D hull through pcl::ConvexHull, which derived its projection plane from three input points
// and read past its own buffer (ASan) on some inputs.
#include <Eigen/Core>
#include <vector>

namespace affordance::core::primgeom {

// Hull vertices in counter-clockwise order, without duplicates or collinear points on its edges.
// Fewer than 3 vertices when all points coincide or are collinear. Non-finite points must not
// be passed (they have no order).
std::vector<Eigen::Vector2d> ConvexHull2D(std::vector<Eigen::Vector2d> points);

// Area of a simple polygon (shoelace), >= 0 whatever the orientation.
double PolygonArea(const std::vector<Eigen::Vector2d>& ring);

}  // namespace affordance::core::primgeom
