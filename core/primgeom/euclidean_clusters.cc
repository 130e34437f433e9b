#include "core/primgeom/euclidean_clusters.h"

#include <algorithm>

namespace affordance::core::primgeom {

std::vector<std::vector<int>> ExtractEuclideanClusters(const KdTree& tree, float tolerance,
                                                       int min_size, int max_size) {
  const Points& points = tree.points();
  std::vector<std::vector<int>> clusters;
  std::vector<char> processed(points.size(), 0);
  std::vector<int> queue, neighbours;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (processed[seed]) continue;
    queue.assign(1, static_cast<int>(seed));
    processed[seed] = 1;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      tree.Radius(points[queue[head]], tolerance, &neighbours);
      for (int j : neighbours) {
        if (processed[j]) continue;
        processed[j] = 1;
        queue.push_back(j);
      }
    }
    const int size = static_cast<int>(queue.size());
    if (size < min_size || size > max_size) continue;
    std::sort(queue.begin(), queue.end());
    clusters.push_back(queue);
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace affordance::core::primgeom
