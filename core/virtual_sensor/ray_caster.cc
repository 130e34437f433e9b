#include "core/virtual_sensor/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/virtual_sensor/scene_faces.h"

namespace affordance::core {
namespace {

struct Box {
  Eigen::Vector3f min, max;
  std::size_t first = 0, end = 0;  // faces [first, end)
};

// Slab test of the ray t * d (from the origin) against an axis-aligned box.
bool RayHitsBox(const Eigen::Vector3f& d, const Box& box) {
  float t0 = 0, t1 = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    const float inv = 1.f / d[a];
    float n = box.min[a] * inv, f = box.max[a] * inv;
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f);
  }
  return t0 <= t1;
}

}  // namespace

void RayCast(const std::vector<PlacedMesh>& scene, const Eigen::Isometry3f& camera_from_world,
             const CameraIntrinsics& k, ImageSize size, DepthRender* out) {
  const SceneFaces faces = BeginRender(scene, camera_from_world, size, out);

  std::vector<Box> boxes;
  std::size_t first = 0;
  for (const PlacedMesh& placed : scene) {
    Box box{Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()),
            Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity()), first,
            first + placed.mesh->triangles.size()};
    for (std::size_t f = box.first; f < box.end; ++f)
      for (const Eigen::Vector3f& c : faces.corner[f]) {
        box.min = box.min.cwiseMin(c);
        box.max = box.max.cwiseMax(c);
      }
    first = box.end;
    if (box.first < box.end) boxes.push_back(box);
  }

  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const Eigen::Vector3f d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.f);
      const std::size_t pixel = std::size_t(v) * size.width + u;
      float best = std::numeric_limits<float>::infinity();
      std::int32_t best_face = -1;
      for (const Box& box : boxes) {
        if (!RayHitsBox(d, box)) continue;
        for (std::size_t f = box.first; f < box.end; ++f) {
          const auto& c = faces.corner[f];
          if (c[0].z() < kRasterNearPlaneM || c[1].z() < kRasterNearPlaneM ||
              c[2].z() < kRasterNearPlaneM)
            continue;
          const Eigen::Vector3f e1 = c[1] - c[0], e2 = c[2] - c[0];
          const Eigen::Vector3f p = d.cross(e2);
          const float det = e1.dot(p);
          if (std::abs(det) < 1e-12f) continue;
          const float inv = 1.f / det;
          const Eigen::Vector3f s = -c[0];
          const float b1 = s.dot(p) * inv;
          if (b1 < 0 || b1 > 1) continue;
          const Eigen::Vector3f q = s.cross(e1);
          const float b2 = d.dot(q) * inv;
          if (b2 < 0 || b1 + b2 > 1) continue;
          const float t = e2.dot(q) * inv;  // d.z() == 1, so t is the depth z
          if (t > 0 && t < best) {
            best = t;
            best_face = static_cast<std::int32_t>(f);
          }
        }
      }
      out->depth[pixel] = best;
      out->face[pixel] = best_face;
    }
  }
}

}  // namespace affordance::core
