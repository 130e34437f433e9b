#pragma once
// Surface normals by PCA of the k nearest neighbours (as pcl::NormalEstimation with setKSearch),
// oriented towards a viewpoint (the sensor origin by default).
#include <vector>

#include "core/cloud.h"
#include "core/search/kdtree.h"

namespace affordance::core::primgeom {

// One unit normal per tree point (in the tree's original order): the eigenvector of the smallest
// eigenvalue of the neighbourhood covariance, flipped so that n . (viewpoint - p) >= 0. A point
// with fewer than 3 neighbours, or a degenerate neighbourhood, gets the unit vector towards the
// viewpoint (or +z when it coincides with the viewpoint).
Points EstimateNormals(const KdTree& tree, int k, const Point& viewpoint = Point::Zero());
// The same for the points `at` only (indices into tree.points(), the neighbours still come from
// the whole tree); every other entry of the result is zero.
Points EstimateNormals(const KdTree& tree, int k, const std::vector<int>& at,
                       const Point& viewpoint = Point::Zero());

}  // namespace affordance::core::primgeom
