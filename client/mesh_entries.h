#pragma once
// Manifest entries that are mesh files (mesh::IsMeshFile) are rendered by the virtual Kinect and
// every view becomes a sample; the others are read as point clouds (core::DescribeAll).
#include <string>
#include <vector>

#include "core/eval/evaluation.h"
#include "core/virtual_sensor/mesh_views.h"
#include "mesh/mesh_loader.h"

namespace affordance::client {

struct MeshSampling {
  core::MeshViewsConfig render;
  mesh::MeshLoadOptions load;
};

std::vector<core::Sample> DescribeEntries(const std::vector<core::ManifestEntry>& entries,
                                          const core::EvalOptions& options,
                                          const MeshSampling& meshes,
                                          std::vector<std::string>* skipped);

}  // namespace affordance::client
