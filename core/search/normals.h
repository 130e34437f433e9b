#pragma once
// Surface normals by PCA of the k nearest neighbours (as pcl::NormalEstimation with setKSearch;
// core/geometry/neighbourhood_pca.h). The one estimator behind the study's PrimGeom normals
// (Section 4.2.2) and KdTree::Normal (point-to-plane ICP).
#include <vector>

#include "core/cloud.h"
#include "core/search/kdtree.h"

namespace affordance::core {

// Unit normal at tree.points()[index], sign unspecified: the eigenvector of the smallest
// eigenvalue of the covariance of its k nearest points (itself included). Zero where it is
// undefined (fewer than 3 neighbours, a degenerate neighbourhood).
Point UnorientedNormal(const KdTree& tree, int index, int k);

// One unit normal per tree point (in the tree's original order), flipped so that
// n . (viewpoint - p) >= 0. Where UnorientedNormal is zero, the unit vector towards the viewpoint
// (or +z when the point coincides with the viewpoint).
Points EstimateNormals(const KdTree& tree, int k, const Point& viewpoint = Point::Zero());
// The same for the points `at` only (indices into tree.points(), the neighbours still come from
// the whole tree); every other entry of the result is zero.
Points EstimateNormals(const KdTree& tree, int k, const std::vector<int>& at,
                       const Point& viewpoint = Point::Zero());

}  // namespace affordance::core
