#include "core/eval/mesh_samples.h"

#include "core/util/parallel_for.h"

namespace affordance::core {

std::vector<Sample> DescribeMeshViews(const std::vector<ManifestEntry>& entries,
                                      const MeshReader& read, const MeshViewsConfig& render,
                                      const EvalOptions& options,
                                      std::vector<std::string>* skipped) {
  std::vector<std::vector<Sample>> described(entries.size());
  std::vector<std::vector<std::string>> errors(entries.size());
  ParallelFor(entries.size(), options.threads, [&](std::size_t i) {
    const ManifestEntry& entry = entries[i];
    StatusOr<TriangleMesh> mesh = read(entry.file);
    if (!mesh.ok()) {
      errors[i].push_back(entry.file + ": " + mesh.status().ToString());
      return;
    }
    auto views = RenderMeshViews(*mesh, render, std::uint64_t{options.seed} * 7919 + i);
    if (!views.ok()) {
      errors[i].push_back(entry.file + ": " + views.status().ToString());
      return;
    }
    for (std::size_t v = 0; v < views->size(); ++v) {
      const std::string name = entry.file + "#view" + std::to_string(v);
      StatusOr<Representation> rep = Describe((*views)[v].cloud, options.pipeline);
      if (rep.ok())
        described[i].push_back(Sample{name, entry.labels, std::move(rep).value(), entry.file});
      else
        errors[i].push_back(name + ": " + rep.status().ToString());
    }
  });
  std::vector<Sample> samples;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    for (Sample& s : described[i]) samples.push_back(std::move(s));
    if (skipped) skipped->insert(skipped->end(), errors[i].begin(), errors[i].end());
  }
  return samples;
}

}  // namespace affordance::core
