#include "core/search/radius_neighbours.h"

#include <algorithm>

#include "core/util/parallel_for.h"

namespace affordance::core {
namespace {

// Points below which one thread does it all (a thread costs more than their searches).
constexpr std::size_t kMinPointsPerThread = 2048;

// Appends the lists of points [begin, end) to *lists (one per radius; offsets relative to the
// start of each list's indices).
void Search(const KdTree& tree, const std::vector<float>& squared, float largest, std::size_t begin,
            std::size_t end, std::vector<NeighbourLists>* lists) {
  const Points& points = tree.points();
  std::vector<int> found;
  std::vector<float> distances;
  for (std::size_t i = begin; i < end; ++i) {
    tree.Radius(points[i], largest, &found, &distances);
    for (std::size_t k = 0; k < squared.size(); ++k) {
      NeighbourLists& list = (*lists)[k];
      for (std::size_t m = 0; m < found.size(); ++m)
        if (distances[m] <= squared[k]) list.indices.push_back(found[m]);
      list.offsets.push_back(static_cast<std::uint32_t>(list.indices.size()));
    }
  }
}

}  // namespace

std::vector<NeighbourLists> AllRadiusNeighbours(const KdTree& tree, const std::vector<float>& radii,
                                                int threads) {
  const std::size_t n = tree.size();
  std::vector<NeighbourLists> lists(radii.size());
  float largest = -1;
  std::vector<float> squared(radii.size());
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const bool valid = radii[k] >= 0;
    if (valid) largest = std::max(largest, radii[k]);
    squared[k] = valid ? radii[k] * radii[k] : -1.0f;  // as Radius: r * r in float
  }
  if (largest < 0) {  // nothing is within any radius
    for (NeighbourLists& list : lists) list.offsets.assign(n + 1, 0);
    return lists;
  }
  const std::size_t blocks = std::clamp<std::size_t>(
      n / kMinPointsPerThread, 1, static_cast<std::size_t>(std::max(1, threads)));
  // Block 0 writes into the result, the others into their own lists, appended afterwards.
  std::vector<std::vector<NeighbourLists>> rest(blocks - 1,
                                                std::vector<NeighbourLists>(radii.size()));
  ParallelFor(blocks, static_cast<int>(blocks), [&](std::size_t b) {
    Search(tree, squared, largest, n * b / blocks, n * (b + 1) / blocks,
           b == 0 ? &lists : &rest[b - 1]);
  });
  for (const std::vector<NeighbourLists>& block : rest) {
    for (std::size_t k = 0; k < radii.size(); ++k) {
      NeighbourLists& list = lists[k];
      const auto base = static_cast<std::uint32_t>(list.indices.size());
      list.indices.insert(list.indices.end(), block[k].indices.begin(), block[k].indices.end());
      for (std::size_t i = 1; i < block[k].offsets.size(); ++i)
        list.offsets.push_back(base + block[k].offsets[i]);
    }
  }
  return lists;
}

}  // namespace affordance::core
