#include "core/geometry/local_surface.h"

#include "core/geometry/neighbourhood_pca.h"

namespace affordance::core {

std::vector<LocalSurface> EstimateLocalSurfaces(const KdTree& tree, const Points& at,
                                                int neighbours, const Point& viewpoint) {
  std::vector<LocalSurface> out(at.size());
  std::vector<int> idx;
  std::vector<float> d2;
  const Points& cloud = tree.points();
  for (std::size_t i = 0; i < at.size(); ++i) {
    tree.KNearest(at[i], neighbours, &idx, &d2);
    if (idx.size() < 3) continue;
    const NeighbourhoodPca pca = AnalyseNeighbourhood(cloud, idx, at[i]);
    out[i].surface_variation = static_cast<float>(pca.surface_variation());
    if (!pca.has_normal()) continue;
    out[i].normal =
        pca.normal.dot(viewpoint - at[i]) < 0 ? Eigen::Vector3f(-pca.normal) : pca.normal;
  }
  return out;
}

}  // namespace affordance::core
