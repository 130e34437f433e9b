#pragma once
// Euclidean cluster extraction [Rus10], with the semantics of pcl::EuclideanClusterExtraction:
// region growing from each unvisited point (in index order) over neighbours within `tolerance`;
// a cluster is kept when min_size <= size <= max_size (larger ones are dropped, not split).
#include <vector>

#include "core/search/kdtree.h"

namespace affordance::core::primgeom {

// Clusters as sorted point indices of tree.points(), largest cluster first (as PCL).
std::vector<std::vector<int>> ExtractEuclideanClusters(const KdTree& tree, float tolerance,
                                                       int min_size, int max_size);

}  // namespace affordance::core::primgeom
