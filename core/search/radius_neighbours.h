#pragma once
// Fixed-radius neighbourhoods of every point of a cloud at once, at several radii, for
// algorithms that visit each point's neighbours (the scene's concave split: the adjacency and
// the PCA normals of the voxels). The answer is KdTree::Radius's, point for point and in its
// order, so a caller switching from per-point Radius calls to these lists computes the same thing
// bit for bit.
//
// Method: one Radius search per point at the largest radius; a smaller radius's list is that one
// less the points beyond it, by the squared distances Radius reports. Radius lists what it finds
// in one order whatever the radius, so the filtered list is in Radius's order too. The points are
// shared out between `threads` threads in contiguous blocks.
#include <cstdint>
#include <vector>

#include "core/search/kdtree.h"

namespace affordance::core {

// Compressed neighbour lists: the neighbours of point i are indices[offsets[i] .. offsets[i+1]).
struct NeighbourLists {
  std::vector<std::uint32_t> offsets{0};  // size: points + 1
  std::vector<int> indices;
  const int* begin(std::uint32_t i) const { return indices.data() + offsets[i]; }
  const int* end(std::uint32_t i) const { return indices.data() + offsets[i + 1]; }
};

// result[k]'s list of point i is exactly tree.Radius(tree.points()[i], radii[k]) -- the point
// itself included, the same indices in the same order -- for every point i and every radius k (a
// negative or NaN radius: empty lists, as Radius). Searches on up to `threads` threads.
std::vector<NeighbourLists> AllRadiusNeighbours(const KdTree& tree, const std::vector<float>& radii,
                                                int threads = 1);

}  // namespace affordance::core
