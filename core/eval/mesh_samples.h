#pragma once
// Teaching from meshes: every mesh of a manifest rendered from the sampled views by the virtual
// Kinect (core/virtual_sensor/mesh_views.h), each view described as a real object cloud is.
// Reading mesh files is the caller's (the mesh/ adapter): the core sees only the arrays.
#include <functional>
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/io/manifest.h"
#include "core/virtual_sensor/mesh_views.h"

namespace affordance::core {

using MeshReader = std::function<StatusOr<TriangleMesh>(const std::string& path)>;

// One Sample per rendered view ("<mesh path>#view<i>", the mesh's labels, group "<mesh path>":
// the views of one mesh are one object to the calibration's probes), meshes in parallel
// (options.threads). Mesh i's views use seed options.seed * 7919 + i. A mesh that cannot be read
// or rendered, or a view that cannot be described, goes to `skipped` with the reason.
std::vector<Sample> DescribeMeshViews(const std::vector<ManifestEntry>& entries,
                                      const MeshReader& read, const MeshViewsConfig& render,
                                      const EvalOptions& options,
                                      std::vector<std::string>* skipped);

}  // namespace affordance::core
