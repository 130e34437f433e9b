#include "core/virtual_sensor/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/virtual_sensor/scene_faces.h"

namespace affordance::core {

void Rasterize(const std::vector<PlacedMesh>& scene, const Eigen::Isometry3f& camera_from_world,
               const CameraIntrinsics& k, ImageSize size, DepthRender* out) {
  const std::size_t pixels = std::size_t(size.width) * size.height;
  out->size = size;
  out->depth.assign(pixels, std::numeric_limits<float>::infinity());
  out->face.assign(pixels, -1);
  const SceneFaces faces = CameraFrameFaces(scene, camera_from_world);
  out->face_normal = faces.normal;
  out->face_id = faces.id;

  for (std::size_t f = 0; f < faces.corner.size(); ++f) {
    const auto& c = faces.corner[f];
    if (c[0].z() < kRasterNearPlaneM || c[1].z() < kRasterNearPlaneM ||
        c[2].z() < kRasterNearPlaneM)
      continue;
    Eigen::Vector2f p[3];
    float inv_z[3];
    for (int i = 0; i < 3; ++i) {
      inv_z[i] = 1.f / c[i].z();
      p[i] = {k.fx * c[i].x() * inv_z[i] + k.cx, k.fy * c[i].y() * inv_z[i] + k.cy};
    }
    const float area =
        (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (!(std::abs(area) > 1e-12f)) continue;  // edge-on or degenerate
    const int u0 =
        std::max(0, static_cast<int>(std::ceil(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int u1 = std::min(size.width - 1,
                            static_cast<int>(std::floor(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int v0 =
        std::max(0, static_cast<int>(std::ceil(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int v1 = std::min(size.height - 1,
                            static_cast<int>(std::floor(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    if (u0 > u1 || v0 > v1) continue;
    // Edge function of the edge opposite vertex i, normalised so that it is the barycentric
    // weight of vertex i: w_i(u, v) = a_i u + b_i v + c_i.
    float a[3], b[3], cst[3];
    const float inv_area = 1.f / area;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2f& s = p[(i + 1) % 3];
      const Eigen::Vector2f& e = p[(i + 2) % 3];
      a[i] = (s.y() - e.y()) * inv_area;
      b[i] = (e.x() - s.x()) * inv_area;
      cst[i] = (s.x() * e.y() - s.y() * e.x()) * inv_area;
    }
    // 1/z is affine in screen space.
    const float za = a[0] * inv_z[0] + a[1] * inv_z[1] + a[2] * inv_z[2];
    const float zb = b[0] * inv_z[0] + b[1] * inv_z[1] + b[2] * inv_z[2];
    const float zc = cst[0] * inv_z[0] + cst[1] * inv_z[1] + cst[2] * inv_z[2];
    const std::int32_t face = static_cast<std::int32_t>(f);
    for (int v = v0; v <= v1; ++v) {
      const float fv = static_cast<float>(v);
      float w0 = a[0] * u0 + b[0] * fv + cst[0];
      float w1 = a[1] * u0 + b[1] * fv + cst[1];
      float w2 = a[2] * u0 + b[2] * fv + cst[2];
      float iz = za * u0 + zb * fv + zc;
      float* depth_row = out->depth.data() + std::size_t(v) * size.width;
      std::int32_t* face_row = out->face.data() + std::size_t(v) * size.width;
      for (int u = u0; u <= u1; ++u) {
        if (w0 >= 0 && w1 >= 0 && w2 >= 0 && iz > 0) {
          const float z = 1.f / iz;
          if (z < depth_row[u]) {
            depth_row[u] = z;
            face_row[u] = face;
          }
        }
        w0 += a[0];
        w1 += a[1];
        w2 += a[2];
        iz += za;
      }
    }
  }
}

}  // namespace affordance::core
