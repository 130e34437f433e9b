#include "core/pipeline/crop_border.h"

#include <algorithm>

#include "core/search/euclidean_clusters.h"

namespace affordance::core {

CropBounds BoundsOf(const Points& points) {
  CropBounds box;
  if (points.empty()) return box;
  box.lo = box.hi = points.front();
  for (const Point& p : points) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

std::uint8_t FacesReached(const Points& points, const std::vector<std::uint32_t>& subset,
                          const CropBounds& box, float margin) {
  std::uint8_t faces = 0;
  for (std::uint32_t i : subset)
    for (int axis = 0; axis < 3; ++axis) {
      if (points[i][axis] <= box.lo[axis] + margin) faces |= std::uint8_t(1u << (2 * axis));
      if (points[i][axis] >= box.hi[axis] - margin) faces |= std::uint8_t(1u << (2 * axis + 1));
    }
  return faces;
}

std::vector<std::uint32_t> InteriorPieces(const Points& points,
                                          const std::vector<std::uint32_t>& subset,
                                          const CropBounds& box, std::uint8_t cut, float margin,
                                          float cluster_tolerance, float min_fraction) {
  std::vector<std::uint32_t> kept;
  if (cut == 0 || subset.empty()) return kept;
  Points part;
  part.reserve(subset.size());
  for (std::uint32_t i : subset) part.push_back(points[i]);
  const double min_size = min_fraction * static_cast<double>(subset.size());
  for (const auto& cluster : EuclideanComponents(part, cluster_tolerance)) {
    if (static_cast<double>(cluster.size()) < min_size) continue;
    if (FacesReached(part, cluster, box, margin) & cut) continue;
    for (std::uint32_t i : cluster) kept.push_back(subset[i]);
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

}  // namespace affordance::core
