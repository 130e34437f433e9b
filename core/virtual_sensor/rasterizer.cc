#include "core/virtual_sensor/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/virtual_sensor/scene_faces.h"

namespace affordance::core {

void Rasterize(const std::vector<PlacedMesh>& scene, const Eigen::Isometry3f& camera_from_world,
               const CameraIntrinsics& k, ImageSize size, DepthRender* out) {
  const SceneFaces faces = BeginRender(scene, camera_from_world, size, out);

  for (std::size_t f = 0; f < faces.corner.size(); ++f) {
    const auto& c = faces.corner[f];
    if (c[0].z() < kRasterNearPlaneM || c[1].z() < kRasterNearPlaneM ||
        c[2].z() < kRasterNearPlaneM)
      continue;
    // Screen positions relative to the first vertex, in double: slivers (a finely tessellated
    // cylinder's cap) have areas far below a pixel, where float edge functions cancel.
    Eigen::Vector2d p[3];
    double inv_z[3];
    for (int i = 0; i < 3; ++i) {
      inv_z[i] = 1.0 / c[i].z();
      p[i] = {k.fx * c[i].x() * inv_z[i] + k.cx, k.fy * c[i].y() * inv_z[i] + k.cy};
    }
    const Eigen::Vector2d origin = p[0];
    for (Eigen::Vector2d& q : p) q -= origin;
    const double area = p[1].x() * p[2].y() - p[1].y() * p[2].x();
    if (!(std::abs(area) > 1e-12)) continue;  // edge-on or degenerate
    const double umin = origin.x() + std::min({p[0].x(), p[1].x(), p[2].x()});
    const double umax = origin.x() + std::max({p[0].x(), p[1].x(), p[2].x()});
    const int u0 = std::max(0, static_cast<int>(std::ceil(umin)));
    const int u1 = std::min(size.width - 1, static_cast<int>(std::floor(umax)));
    const int v0 = std::max(
        0, static_cast<int>(std::ceil(origin.y() + std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int v1 = std::min(
        size.height - 1,
        static_cast<int>(std::floor(origin.y() + std::max({p[0].y(), p[1].y(), p[2].y()}))));
    if (u0 > u1 || v0 > v1) continue;
    // Edge function of the edge opposite vertex i, normalised to the barycentric weight of vertex
    // i: w_i = a_i x + b_i y + c_i at (x, y) = (u, v) - origin.
    double a[3], b[3], cst[3], inv_a[3];
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d& s = p[(i + 1) % 3];
      const Eigen::Vector2d& e = p[(i + 2) % 3];
      a[i] = (s.y() - e.y()) / area;
      b[i] = (e.x() - s.x()) / area;
      cst[i] = (s.x() * e.y() - s.y() * e.x()) / area;
      inv_a[i] = a[i] != 0 ? 1 / a[i] : 0;
    }
    // 1/z is affine in screen space.
    const double za = a[0] * inv_z[0] + a[1] * inv_z[1] + a[2] * inv_z[2];
    const double zb = b[0] * inv_z[0] + b[1] * inv_z[1] + b[2] * inv_z[2];
    const double zc = cst[0] * inv_z[0] + cst[1] * inv_z[1] + cst[2] * inv_z[2];
    const std::int32_t face = static_cast<std::int32_t>(f);
    for (int v = v0; v <= v1; ++v) {
      // The row's span: where every edge function is >= 0 (solved per edge, not tested per pixel,
      // so a sliver costs its few pixels, not its bounding box).
      const double y = v - origin.y();
      double lo = u0 - origin.x(), hi = u1 - origin.x();
      bool empty = false;
      for (int i = 0; i < 3; ++i) {
        const double row = b[i] * y + cst[i];
        if (a[i] > 0) {
          lo = std::max(lo, -row * inv_a[i]);
        } else if (a[i] < 0) {
          hi = std::min(hi, -row * inv_a[i]);
        } else if (row < 0) {
          empty = true;
        }
      }
      if (empty || lo > hi) continue;
      const int first = static_cast<int>(std::ceil(lo + origin.x()));
      const int last = static_cast<int>(std::floor(hi + origin.x()));
      float* depth_row = out->depth.data() + std::size_t(v) * size.width;
      std::int32_t* face_row = out->face.data() + std::size_t(v) * size.width;
      for (int u = first; u <= last; ++u) {
        const double iz = za * (u - origin.x()) + zb * y + zc;
        if (!(iz > 0)) continue;
        const float z = static_cast<float>(1.0 / iz);
        if (z < depth_row[u]) {
          depth_row[u] = z;
          face_row[u] = face;
        }
      }
    }
  }
}

}  // namespace affordance::core
