#include "mesh/mesh_loader.h"

#include <assimp/BaseImporter.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <system_error>
#include <vector>

#include "mesh/declared_counts.h"

namespace affordance::mesh {
namespace {

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// A PLY header declaring "element face N" with N > 0 (the header ends at "end_header").
bool PlyHasFaces(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int lines = 0; lines < 200 && std::getline(in, line); ++lines) {
    if (line.rfind("end_header", 0) == 0) return false;
    long count = 0;
    if (std::sscanf(line.c_str(), "element face %ld", &count) == 1 && count > 0) return true;
  }
  return false;
}

// Every face names at least one vertex, and only vertices that exist (a truncated PLY yields
// faces without indices, which assimp's triangulation asserts on).
core::Status CheckRawFaces(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 0 || face.mIndices == nullptr)
        return core::InvalidArgument("face " + std::to_string(f) + " has no vertices");
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices)
          return core::InvalidArgument("face " + std::to_string(f) +
                                       " refers to a vertex that does not exist");
    }
  }
  return core::Status::Ok();
}

// Leaves only the readers for the file's extension in `importer`. Otherwise assimp, when that
// reader fails, tries every reader whose signature the bytes resemble (an OBJ read as OFF, a PLY
// magic in any case), which reaches readers no check here has looked at. Returns false when no
// reader knows the extension.
bool KeepOnlyReadersFor(const std::string& extension, Assimp::Importer* importer) {
  const std::string bare = extension.empty() ? extension : extension.substr(1);
  std::vector<std::unique_ptr<Assimp::BaseImporter>> others;
  bool kept = false;
  for (std::size_t i = importer->GetImporterCount(); i-- > 0;) {
    Assimp::BaseImporter* reader = importer->GetImporter(i);
    std::set<std::string> extensions;
    reader->GetExtensionList(extensions);
    if (extensions.count(bare) != 0) {
      kept = true;
      continue;
    }
    // UnregisterLoader hands the reader back without deleting it.
    if (importer->UnregisterLoader(reader) == aiReturn_SUCCESS) others.emplace_back(reader);
  }
  return kept;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

bool IsMeshFile(const std::string& path) {
  static const char* const kMeshExtensions[] = {".obj", ".stl", ".off", ".gltf",
                                                ".glb", ".dae", ".3ds", ".fbx"};
  const std::string ext = LowerExtension(path);
  if (ext == ".ply") return PlyHasFaces(path);
  return std::find(std::begin(kMeshExtensions), std::end(kMeshExtensions), ext) !=
         std::end(kMeshExtensions);
}

core::StatusOr<core::TriangleMesh> LoadMesh(const std::string& path,
                                            const MeshLoadOptions& options) {
  if (!(options.scale > 0 && std::isfinite(options.scale)))
    return core::InvalidArgument("mesh scale must be a positive number");
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) return core::NotFound("cannot read mesh " + path + ": " + ec.message());
  if (bytes > options.max_file_bytes)
    return core::ResourceExhausted("mesh file " + path + " is " + std::to_string(bytes) +
                                   " bytes, more than the limit of " +
                                   std::to_string(options.max_file_bytes));

  const std::string extension = LowerExtension(path);
  if (core::Status st = CheckDeclaredCounts(ReadAll(path), extension, options); !st.ok())
    return core::Status(st.code(), "cannot read mesh " + path + ": " + st.message());

  Assimp::Importer importer;
  if (!KeepOnlyReadersFor(extension, &importer))
    return core::InvalidArgument("cannot read mesh " + path + ": no mesh reader for '" + extension +
                                 "' files");
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Read and validate first; assimp's post-processing asserts (aborts) on some malformed input
  // its validation lets through, so the raw faces are checked before it runs.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr)
    return core::InvalidArgument("cannot read mesh " + path + ": " + importer.GetErrorString());
  if (core::Status st = CheckRawFaces(*scene); !st.ok())
    return core::InvalidArgument("cannot read mesh " + path + ": " + st.message());
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (scene == nullptr)
    return core::InvalidArgument("cannot read mesh " + path + ": " + importer.GetErrorString());

  core::TriangleMesh mesh;
  std::size_t vertices = 0, faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    vertices += scene->mMeshes[m]->mNumVertices;
    faces += scene->mMeshes[m]->mNumFaces;
  }
  if (vertices > options.limits.max_vertices || faces > options.limits.max_triangles)
    return core::ResourceExhausted("mesh " + path + " has " + std::to_string(vertices) +
                                   " vertices and " + std::to_string(faces) +
                                   " faces, more than the limits of " +
                                   std::to_string(options.limits.max_vertices) + " and " +
                                   std::to_string(options.limits.max_triangles));
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const aiVector3D& p = in->mVertices[v];
      // y-up files: (x, y, z) -> (x, -z, y) keeps the frame right-handed with +z up.
      mesh.vertices.push_back(options.scale * (options.y_up ? Eigen::Vector3f(p.x, -p.z, p.y)
                                                            : Eigen::Vector3f(p.x, p.y, p.z)));
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                  base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  if (core::Status st = core::ValidateMesh(mesh, options.limits); !st.ok())
    return core::Status(st.code(), path + ": " + st.message());
  return mesh;
}

}  // namespace affordance::mesh
