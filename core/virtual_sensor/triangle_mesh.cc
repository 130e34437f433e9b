#include "core/virtual_sensor/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

namespace affordance::core {
namespace {

std::string Metres(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g m", v);
  return text;
}

// Fraction of undirected edges used by more than two triangles.
double NonManifoldEdgeFraction(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, int> uses;
  uses.reserve(mesh.triangles.size() * 3);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = static_cast<std::uint32_t>(t[e]);
      const std::uint32_t b = static_cast<std::uint32_t>(t[(e + 1) % 3]);
      ++uses[(std::uint64_t{std::min(a, b)} << 32) | std::max(a, b)];
    }
  }
  std::size_t non_manifold = 0;
  for (const auto& [edge, count] : uses) non_manifold += count > 2;
  return uses.empty() ? 0.0 : static_cast<double>(non_manifold) / uses.size();
}

}  // namespace

MeshBounds Bounds(const TriangleMesh& mesh) {
  MeshBounds b;
  if (mesh.vertices.empty()) return b;
  b.min = b.max = mesh.vertices.front();
  for (const Eigen::Vector3f& v : mesh.vertices) {
    b.min = b.min.cwiseMin(v);
    b.max = b.max.cwiseMax(v);
  }
  return b;
}

Status ValidateMesh(const TriangleMesh& mesh, const MeshLimits& limits) {
  if (mesh.vertices.empty() || mesh.triangles.empty())
    return InvalidArgument("mesh is empty (" + std::to_string(mesh.vertices.size()) +
                           " vertices, " + std::to_string(mesh.triangles.size()) + " triangles)");
  if (mesh.vertices.size() > limits.max_vertices)
    return ResourceExhausted("mesh has " + std::to_string(mesh.vertices.size()) +
                             " vertices, more than the limit of " +
                             std::to_string(limits.max_vertices));
  if (mesh.triangles.size() > limits.max_triangles)
    return ResourceExhausted("mesh has " + std::to_string(mesh.triangles.size()) +
                             " triangles, more than the limit of " +
                             std::to_string(limits.max_triangles));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      return InvalidArgument("mesh vertex " + std::to_string(i) + " is not finite (NaN or inf)");
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= n)
      return InvalidArgument("mesh triangle " + std::to_string(i) +
                             " refers to a vertex that does not exist");
  }
  const float size = Bounds(mesh).size().maxCoeff();
  if (size > limits.max_size_m)
    return InvalidArgument("mesh is " + Metres(size) + " across, more than " +
                           Metres(limits.max_size_m) +
                           ": not in metres? (millimetres: scale 0.001)");
  if (size < limits.min_size_m)
    return InvalidArgument("mesh is " + Metres(size) + " across, less than " +
                           Metres(limits.min_size_m) + ": not in metres?");
  const double soup = NonManifoldEdgeFraction(mesh);
  if (soup > limits.max_non_manifold_edge_fraction)
    return InvalidArgument("mesh is not a surface: " + std::to_string(int(100 * soup + 0.5)) +
                           "% of its edges are shared by more than two triangles");
  return Status::Ok();
}

void NormalizePlacement(TriangleMesh* mesh, float scale) {
  for (Eigen::Vector3f& v : mesh->vertices) v *= scale;
  const MeshBounds b = Bounds(*mesh);
  const Eigen::Vector3f shift(-b.centre().x(), -b.centre().y(), -b.min.z());
  for (Eigen::Vector3f& v : mesh->vertices) v += shift;
}

}  // namespace affordance::core
