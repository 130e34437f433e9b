#pragma once
// Euclidean clustering [Rus10]: the connected components of the graph that links two points
// closer than `tolerance` (and, when a link predicate is given, for which it holds). The study's
// PrimGeom splits an object into such clusters before fitting shapes (Section 4.2.2, 2 cm); the
// scene segmentation and the object isolation use the same components.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/cloud.h"
#include "core/search/kdtree.h"

namespace affordance::core {

// Whether two points within tolerance of each other may be linked (e.g. similar colour); it must
// be symmetric. Empty: every such pair is linked.
using LinkPredicate = std::function<bool(std::uint32_t, std::uint32_t)>;

// Every component as ascending indices into tree.points(), in the order of their smallest index.
std::vector<std::vector<std::uint32_t>> EuclideanComponents(const KdTree& tree, float tolerance,
                                                            const LinkPredicate& linkable = {});
// The same over `points` (a kd-tree is built only when the points crowd the grid, see the .cc).
std::vector<std::vector<std::uint32_t>> EuclideanComponents(const Points& points, float tolerance,
                                                            const LinkPredicate& linkable = {});

// The result of pcl::EuclideanClusterExtraction: the components with min_size <= size <=
// max_size (larger ones are dropped, not split), largest first, ties in the order of their
// smallest index (PCL grows them from each unvisited point in index order); sorted indices.
std::vector<std::vector<int>> ExtractEuclideanClusters(const KdTree& tree, float tolerance,
                                                       int min_size, int max_size);

}  // namespace affordance::core
