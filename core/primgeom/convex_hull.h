#pragma once
// Convex hull measures by our own exact hulls (hull_2d.h, hull_3d.h; the study used Qhull through
// pcl::ConvexHull, which tests/core/primgeom_pcl_test.cc keeps as the reference). Degenerate
// input (too few points, collinear, flat) is detected first; the measures are then 0 (or the
// flat limit, see below).
#include "core/cloud.h"

namespace affordance::core::primgeom {

struct HullMeasures {
  float area_m2 = 0;    // surface area of the 3-D hull
  float volume_m3 = 0;  // volume of the 3-D hull; 0 when the points are flat
};

// 3-D hull. For flat points (no thickness) volume 0 and area twice the planar hull area (the
// limit of a thin hull); for collinear points both 0.
HullMeasures ConvexHull3D(const Points& points);

// Area of the 2-D hull of the points projected onto the plane with unit normal `normal`
// (0 for fewer than 3 points or collinear projections).
float PlanarHullArea(const Points& points, const Point& normal);

}  // namespace affordance::core::primgeom
