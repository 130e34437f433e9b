#include "core/virtual_sensor/scene_faces.h"

#include <limits>

namespace affordance::core {

SceneFaces CameraFrameFaces(const std::vector<PlacedMesh>& scene,
                            const Eigen::Isometry3f& camera_from_world) {
  SceneFaces faces;
  std::size_t total = 0;
  for (const PlacedMesh& placed : scene) total += placed.mesh->triangles.size();
  faces.corner.reserve(total);
  faces.normal.reserve(total);
  faces.id.reserve(total);
  std::vector<Eigen::Vector3f> camera_vertices;
  for (const PlacedMesh& placed : scene) {
    const Eigen::Isometry3f camera_from_mesh = camera_from_world * placed.world_from_mesh;
    camera_vertices.resize(placed.mesh->vertices.size());
    for (std::size_t i = 0; i < camera_vertices.size(); ++i)
      camera_vertices[i] = camera_from_mesh * placed.mesh->vertices[i];
    for (const Eigen::Vector3i& t : placed.mesh->triangles) {
      const std::array<Eigen::Vector3f, 3> c{camera_vertices[t[0]], camera_vertices[t[1]],
                                             camera_vertices[t[2]]};
      faces.corner.push_back(c);
      faces.normal.push_back((c[1] - c[0]).cross(c[2] - c[0]).normalized());
      faces.id.push_back(placed.id);
    }
  }
  return faces;
}

SceneFaces BeginRender(const std::vector<PlacedMesh>& scene,
                       const Eigen::Isometry3f& camera_from_world, ImageSize size,
                       DepthRender* out) {
  const std::size_t pixels = std::size_t(size.width) * size.height;
  out->size = size;
  out->depth.assign(pixels, std::numeric_limits<float>::infinity());
  out->face.assign(pixels, -1);
  out->first_column = 0, out->end_column = size.width, out->first_row = 0,
  out->end_row = size.height;
  SceneFaces faces = CameraFrameFaces(scene, camera_from_world);
  out->face_normal = faces.normal;
  out->face_id = faces.id;
  return faces;
}

}  // namespace affordance::core
