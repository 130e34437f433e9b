#include "core/primgeom/shape_model.h"

#include <algorithm>
#include <cmath>

namespace affordance::core::primgeom {

int ShapeModel::CountInliers(const Coefficients& coefficients, const OrientedPoints& cloud,
                             const std::vector<int>& indices, float threshold, int at_least) const {
  int count = 0;
  const int n = static_cast<int>(indices.size());
  for (int k = 0; k < n && count + n - k >= at_least; ++k) {
    const int i = indices[k];
    count += IsInlier(coefficients, cloud.points[i], cloud.normals[i], threshold);
  }
  return count;
}

}  // namespace affordance::core::primgeom
