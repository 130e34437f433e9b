#include "core/scene/voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/scene/scene_threads.h"
#include "core/util/stable_radix_sort.h"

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
  Point lo = points[indices[0]], hi = lo;
  for (std::uint32_t i : indices) {
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  const auto cell_of = [&](const Point& p) { return ((p - lo) / leaf).array().floor().eval(); };
  // Subtraction, division by leaf > 0 and floor never decrease: the highest cell along each axis
  // is that of hi, which some point attains.
  constexpr std::int64_t kCells = std::int64_t{1} << 21;
  const Eigen::Array3f top = cell_of(hi);
  if ((top >= static_cast<float>(kCells)).any()) {
    return ResourceExhausted("scene extent too large for voxel size " + std::to_string(leaf));
  }
  // Cells are numbered x + nx * (y + ny * z): the order of (z, y, x), with keys as short as the
  // extent allows, so that the radix sort runs as few digits as the scene needs. Equal cells keep
  // the order of `indices`; ascending indices make it the order of std::sort of (cell, index),
  // which the members of a voxel and the sums of its centroid follow.
  const std::uint64_t nx = static_cast<std::uint64_t>(top.x()) + 1;
  const std::uint64_t ny = static_cast<std::uint64_t>(top.y()) + 1;
  std::vector<KeyedIndex> keyed(indices.size());
  ForBlocks(indices.size(), 64 * 1024, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const Eigen::Array3f cell = cell_of(points[indices[k]]);
      const auto x = static_cast<std::uint64_t>(cell.x());
      const auto y = static_cast<std::uint64_t>(cell.y());
      const auto z = static_cast<std::uint64_t>(cell.z());
      keyed[k] = {x + nx * (y + ny * z), indices[k]};
    }
  });
  std::vector<KeyedIndex> scratch;
  if (!std::is_sorted(indices.begin(), indices.end())) {
    std::sort(keyed.begin(), keyed.end(),
              [](const KeyedIndex& a, const KeyedIndex& b) { return a.value < b.value; });
  }
  StableRadixSortByKey(&keyed, &scratch);
  // Members in that order, each voxel's centroid the double mean of its members in that order:
  // in two halves cut between voxels, on the two cores, joined in order.
  const std::size_t n = keyed.size();
  std::vector<std::size_t> bounds = {0, n};
  if (n >= 128 * 1024) {
    std::size_t cut = n / 2;
    while (cut < n && keyed[cut].key == keyed[cut - 1].key) ++cut;
    bounds = {0, cut, n};
  }
  std::vector<Points> centroids(bounds.size() - 1);
  std::vector<std::vector<std::uint32_t>> ends(bounds.size() - 1);
  grid.members.resize(n);
  ParallelFor(bounds.size() - 1, kSceneThreads, [&](std::size_t block) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t k = bounds[block], first = k; k < bounds[block + 1]; ++k) {
      grid.members[k] = keyed[k].value;
      sum += points[keyed[k].value].cast<double>();
      if (k + 1 == n || keyed[k + 1].key != keyed[k].key) {
        centroids[block].push_back((sum / static_cast<double>(k + 1 - first)).cast<float>());
        ends[block].push_back(static_cast<std::uint32_t>(k + 1));
        sum.setZero();
        first = k + 1;
      }
    }
  });
  for (std::size_t block = 0; block < centroids.size(); ++block) {
    grid.centroids.insert(grid.centroids.end(), centroids[block].begin(), centroids[block].end());
    grid.offsets.insert(grid.offsets.end(), ends[block].begin(), ends[block].end());
  }
  return grid;
}

}  // namespace affordance::core::scene_internal
