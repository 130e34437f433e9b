#include "core/scene/voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace affordance::core::scene_internal {

StatusOr<VoxelGrid> BuildVoxelGrid(const Points& points, const std::vector<std::uint32_t>& indices,
                                   float leaf) {
  VoxelGrid grid;
  grid.offsets.push_back(0);
  if (indices.empty()) return grid;
  if (!(leaf > 0)) {
    for (std::uint32_t i : indices) {
      grid.centroids.push_back(points[i]);
      grid.members.push_back(i);
      grid.offsets.push_back(static_cast<std::uint32_t>(grid.members.size()));
    }
    return grid;
  }
  Point lo = points[indices[0]];
  for (std::uint32_t i : indices) lo = lo.cwiseMin(points[i]);
  constexpr std::int64_t kCells = std::int64_t{1} << 21;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(indices.size());
  for (std::uint32_t i : indices) {
    const Eigen::Array3f cell = ((points[i] - lo) / leaf).array().floor();
    if ((cell >= static_cast<float>(kCells)).any()) {
      return ResourceExhausted("scene extent too large for voxel size " + std::to_string(leaf));
    }
    const auto x = static_cast<std::uint64_t>(cell.x());
    const auto y = static_cast<std::uint64_t>(cell.y());
    const auto z = static_cast<std::uint64_t>(cell.z());
    keyed.emplace_back(x | (y << 21) | (z << 42), i);
  }
  std::sort(keyed.begin(), keyed.end());
  grid.members.reserve(keyed.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    grid.members.push_back(keyed[k].second);
    sum += points[keyed[k].second].cast<double>();
    if (k + 1 == keyed.size() || keyed[k + 1].first != keyed[k].first) {
      const std::uint32_t begin = grid.offsets.back();
      const auto end = static_cast<std::uint32_t>(grid.members.size());
      grid.centroids.push_back((sum / static_cast<double>(end - begin)).cast<float>());
      grid.offsets.push_back(end);
      sum.setZero();
    }
  }
  return grid;
}

}  // namespace affordance::core::scene_internal
