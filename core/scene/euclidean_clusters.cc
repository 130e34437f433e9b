#include "core/scene/euclidean_clusters.h"

#include "core/search/kdtree.h"

namespace affordance::core::scene_internal {

std::vector<std::vector<std::uint32_t>> EuclideanClusters(
    const Points& points, float tolerance,
    const std::function<bool(std::uint32_t, std::uint32_t)>& linkable) {
  std::vector<std::vector<std::uint32_t>> clusters;
  if (points.empty()) return clusters;
  const KdTree tree(points);
  std::vector<bool> seen(points.size(), false);
  std::vector<int> neighbours;
  for (std::uint32_t seed = 0; seed < points.size(); ++seed) {
    if (seen[seed]) continue;
    std::vector<std::uint32_t> cluster{seed};
    seen[seed] = true;
    for (std::size_t head = 0; head < cluster.size(); ++head) {
      tree.Radius(points[cluster[head]], tolerance, &neighbours);
      for (int n : neighbours) {
        const auto candidate = static_cast<std::uint32_t>(n);
        if (!seen[candidate] && (!linkable || linkable(cluster[head], candidate))) {
          seen[candidate] = true;
          cluster.push_back(candidate);
        }
      }
    }
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

}  // namespace affordance::core::scene_internal
