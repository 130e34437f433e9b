#pragma once
// Exact 3-D convex hull measures (incremental hull in doubles). Replaces Qhull through
// pcl::ConvexHull: in sanitizer builds Eigen's aligned allocator differs between our code and
// the prebuilt PCL, so the hull vertices PCL allocated were freed with the wrong layout (ASan).
#include <Eigen/Core>
#include <vector>

namespace affordance::core::primgeom {

struct Hull3DMeasures {
  double area = 0;    // surface area of the hull
  double volume = 0;  // its volume
  bool ok = false;    // false: fewer than 4 points not in one plane (measures 0)
};

// Points must be finite. Points within a tiny tolerance (1e-10 of the cloud's extent) of the
// current hull count as inside, which changes the measures by no more than that tolerance.
Hull3DMeasures ConvexHull3DMeasures(const std::vector<Eigen::Vector3d>& points);

}  // namespace affordance::core::primgeom
