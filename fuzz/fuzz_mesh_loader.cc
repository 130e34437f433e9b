// Mesh file bytes -> mesh::LoadMesh (assimp, then the declared-count and raw-face checks and
// core::ValidateMesh), once per extension assimp is asked to read them as. Seeds: tests/data/mesh/.
// LoadMesh must return a Status for any input: no crash, no assimp assertion.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "mesh/mesh_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    char name[] = "/tmp/fuzz_mesh_loader_XXXXXX";
    const char* made = mkdtemp(name);
    return std::string(made ? made : "/tmp");
  }();
  affordance::mesh::MeshLoadOptions options;
  options.max_file_bytes = 1 << 20;
  options.limits.max_vertices = 100000;
  options.limits.max_triangles = 200000;
  for (const char* ext : {".obj", ".stl", ".ply", ".off", ".glb"}) {
    const std::string path = dir + "/input" + ext;
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    (void)affordance::mesh::LoadMesh(path, options);
    std::remove(path.c_str());
  }
  return 0;
}
