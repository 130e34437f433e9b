#pragma once
// Voxel grid with the map back to the input: voxel v holds input indices
// members[offsets[v] .. offsets[v+1]) and their centroid. Internal to core/scene.
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core::scene_internal {

struct VoxelGrid {
  Points centroids;
  std::vector<std::uint32_t> offsets;  // size centroids.size() + 1
  std::vector<std::uint32_t> members;  // input indices grouped by voxel
};

// leaf <= 0: one voxel per point. ResourceExhausted if the extent needs more than 2^21 cells
// along an axis.
StatusOr<VoxelGrid> BuildVoxelGrid(const Points& points, const std::vector<std::uint32_t>& indices,
                                   float leaf);

}  // namespace affordance::core::scene_internal
