#include "core/primgeom/shape_model.h"

namespace affordance::core::primgeom {

PackedPoints::PackedPoints(const OrientedPoints& cloud, const std::vector<int>& indices)
    : index(indices), size(static_cast<int>(indices.size())) {
  const std::size_t padded = (indices.size() + kBlock - 1) / kBlock * kBlock;
  for (std::vector<float>* column : {&x, &y, &z, &nx, &ny, &nz}) column->reserve(padded);
  for (std::size_t k = 0; k < padded; ++k) {
    if (indices.empty()) break;
    const int i = indices[std::min(k, indices.size() - 1)];
    const Point& p = cloud.points[i];
    const Point& n = cloud.normals[i];
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
    nx.push_back(n.x());
    ny.push_back(n.y());
    nz.push_back(n.z());
  }
}

}  // namespace affordance::core::primgeom
