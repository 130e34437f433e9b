#pragma once
// Per-point local surface by PCA of the k nearest neighbours: unit normal (oriented towards the
// viewpoint) and surface variation lambda_min / (sum of eigenvalues), 0 for a plane, 1/3 for an
// isotropic blob.
#include <vector>

#include "core/cloud.h"
#include "core/search/kdtree.h"

namespace affordance::core {

struct LocalSurface {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float surface_variation = 0;
};

std::vector<LocalSurface> EstimateLocalSurfaces(const KdTree& tree, const Points& at,
                                                int neighbours,
                                                const Point& viewpoint = Point::Zero());

}  // namespace affordance::core
