#include "client/mesh_entries.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/eval/mesh_samples.h"
#include "core/io/pcd_writer.h"

namespace affordance::client {

std::vector<core::Sample> DescribeEntries(const std::vector<core::ManifestEntry>& entries,
                                          const core::EvalOptions& options,
                                          const MeshSampling& meshes,
                                          std::vector<std::string>* skipped) {
  std::vector<core::ManifestEntry> clouds, mesh_files;
  for (const core::ManifestEntry& e : entries)
    (mesh::IsMeshFile(e.file) ? mesh_files : clouds).push_back(e);
  std::vector<core::Sample> samples = core::DescribeAll(clouds, options, skipped);
  if (mesh_files.empty()) return samples;
  const mesh::MeshLoadOptions load = meshes.load;
  std::vector<core::Sample> views = core::DescribeMeshViews(
      mesh_files, [&](const std::string& path) { return mesh::LoadMesh(path, load); },
      meshes.render, options, skipped);
  for (core::Sample& s : views) samples.push_back(std::move(s));
  return samples;
}

}  // namespace affordance::client

namespace affordance::client {

core::StatusOr<std::vector<MeshViewUpload>> RenderMeshForTeach(const std::string& path,
                                                               const MeshSampling& sampling,
                                                               std::uint64_t seed) {
  AFF_ASSIGN_OR_RETURN(const core::TriangleMesh mesh, mesh::LoadMesh(path, sampling.load));
  AFF_ASSIGN_OR_RETURN(const std::vector<core::MeshView> views,
                       core::RenderMeshViews(mesh, sampling.render, seed));
  std::ifstream in(path, std::ios::binary);
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a 64
  for (char c; in.get(c);) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  const std::string name = std::filesystem::path(path).filename().string();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  std::vector<MeshViewUpload> uploads;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const core::MeshView& view = views[i];
    const Eigen::Vector3f t = view.camera_from_mesh.translation();
    const Eigen::Quaternionf q(view.camera_from_mesh.linear());
    char note[200];
    std::snprintf(note, sizeof note,
                  "view %zu of %zu, camera_from_mesh t=(%.4f %.4f %.4f) m q=(%.5f %.5f %.5f %.5f)",
                  i + 1, views.size(), t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z());
    uploads.push_back({core::WritePcd(view.cloud), name, "mesh:" + name + " fnv1a64:" + hex, note});
  }
  return uploads;
}

}  // namespace affordance::client
