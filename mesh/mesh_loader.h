#pragma once
// Reads a mesh file with assimp into a core::TriangleMesh, checked by core::ValidateMesh.
#include <cstdint>
#include <string>

#include "core/status.h"
#include "core/virtual_sensor/triangle_mesh.h"

namespace affordance::mesh {

struct MeshLoadOptions {
  float scale = 1.0f;  // file units to metres (0.001 for a model in millimetres)
  bool y_up = false;   // the file's up axis is +y (glTF, many OBJ exporters); +z otherwise
  std::uint64_t max_file_bytes = 256ull << 20;
  core::MeshLimits limits;
};

// Every triangle of every mesh in the file (node transforms applied, polygons triangulated,
// points and lines dropped), scaled to metres, +z up. NotFound for a missing file,
// ResourceExhausted above the size limits, InvalidArgument for anything assimp cannot read or
// ValidateMesh rejects (empty, NaN vertices, implausible size, triangle soup).
core::StatusOr<core::TriangleMesh> LoadMesh(const std::string& path,
                                            const MeshLoadOptions& options = {});

// True for the extensions read as meshes (obj stl off gltf glb dae 3ds fbx, case-insensitive) and
// for a .ply whose header declares faces (a .ply without faces is a point cloud).
bool IsMeshFile(const std::string& path);

}  // namespace affordance::mesh
