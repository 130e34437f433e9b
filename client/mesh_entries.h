#pragma once
// Manifest entries that are mesh files (mesh::IsMeshFile) are rendered by the virtual Kinect and
// every view becomes a sample; the others are read as point clouds (core::DescribeAll).
#include <cstdint>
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

namespace affordance::client {

// One rendered view of a mesh to teach, with its provenance: the mesh file's name and content
// hash (FNV-1a 64 of its bytes) and the view pose.
struct MeshViewUpload {
  std::string pcd;     // the view's object cloud, binary PCD
  std::string name;    // the mesh file's name
  std::string source;  // "mesh:<name> fnv1a64:<hex>"
  std::string note;    // "view I of N, camera_from_mesh t=(x y z) m q=(w x y z)"
};

// Loads `path` (mesh::LoadMesh) and renders its views; the status of the first failure.
core::StatusOr<std::vector<MeshViewUpload>> RenderMeshForTeach(const std::string& path,
                                                               const MeshSampling& sampling,
                                                               std::uint64_t seed);

}  // namespace affordance::client
