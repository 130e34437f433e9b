#pragma once
// Centroid and principal extents of a point set.
#include "core/cloud.h"

namespace affordance::core::primgeom {

struct ShapeStats {
  Point centroid = Point::Zero();
  Eigen::Vector3f extent = Eigen::Vector3f::Zero();  // ranges along the principal axes, descending
};

ShapeStats ComputeShapeStats(const Points& points);

}  // namespace affordance::core::primgeom
