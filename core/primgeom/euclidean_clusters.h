#pragma once
// Euclidean cluster extraction [Rus10], with the result of pcl::EuclideanClusterExtraction: the
// connected components of the points under "within `tolerance`" (PCL grows them from each
// unvisited point in index order); a cluster is kept when min_size <= size <= max_size (larger
// ones are dropped, not split).
#include <vector>

#include "core/search/kdtree.h"

namespace affordance::core::primgeom {

// Clusters as sorted point indices of tree.points(), largest cluster first (as PCL).
std::vector<std::vector<int>> ExtractEuclideanClusters(const KdTree& tree, float tolerance,
                                                       int min_size, int max_size);

}  // namespace affordance::core::primgeom
