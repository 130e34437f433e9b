#include "client/mesh_entries.h"

#include "core/eval/mesh_samples.h"

namespace affordance::client {

std::vector<core::Sample> DescribeEntries(const std::vector<core::ManifestEntry>& entries,
                                          const core::EvalOptions& options,
                                          const MeshSampling& meshes,
                                          std::vector<std::string>* skipped) {
  std::vector<core::ManifestEntry> clouds, mesh_files;
  for (const core::ManifestEntry& e : entries)
    (mesh::IsMeshFile(e.path) ? mesh_files : clouds).push_back(e);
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
