#pragma once
// Writes a core::TriangleMesh with assimp's exporter, the format chosen by the extension:
// .obj, .stl (binary), .ply, .gltf or .glb. Generated models (scripts/evaluate) use it.
#include <string>

#include "core/status.h"
#include "core/virtual_sensor/triangle_mesh.h"

namespace affordance::mesh {

// InvalidArgument for another extension or an empty mesh, Internal when assimp fails.
core::Status WriteMesh(const std::string& path, const core::TriangleMesh& mesh);

}  // namespace affordance::mesh
