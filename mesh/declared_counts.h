#pragma once
// Element counts a mesh file's header declares, checked against the file's size and the limits
// before assimp reads it: assimp's readers allocate what a header declares before they find that
// the file cannot hold it (two billion faces declared in 60 bytes is a 32 GB allocation).
#include <string>

#include "core/status.h"
#include "mesh/mesh_loader.h"

namespace affordance::mesh {

// `bytes` is the whole file and `extension` its lower-case extension with the dot. PLY (by
// extension or a "ply" magic in any case) goes through the core's strict header parser, which also
// refuses the headers assimp's PLY reader loops on. OFF (by extension or an "OFF" magic with any of
// its ST/C/N/4/n prefixes) is tokenised as assimp's OFF reader does: counts may follow the magic
// without a space, '#' lines are comments. ResourceExhausted above the limits, InvalidArgument for
// counts the file is too small to hold or an OFF header without counts; Ok for other formats.
core::Status CheckDeclaredCounts(const std::string& bytes, const std::string& extension,
                                 const MeshLoadOptions& options);

}  // namespace affordance::mesh
