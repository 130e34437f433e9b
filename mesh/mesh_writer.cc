#include "mesh/mesh_writer.h"

#include <assimp/material.h>
#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <filesystem>
#include <map>

namespace affordance::mesh {
namespace {

// Owns what it allocates: aiScene's destructor frees meshes, materials and nodes.
std::unique_ptr<aiScene> ToScene(const core::TriangleMesh& mesh) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { new aiMesh() };
  aiMesh* out = scene->mMeshes[0];
  out->mMaterialIndex = 0;
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  out->mVertices = new aiVector3D[out->mNumVertices];
  for (unsigned i = 0; i < out->mNumVertices; ++i) {
    const Eigen::Vector3f& v = mesh.vertices[i];
    out->mVertices[i] = aiVector3D(v.x(), v.y(), v.z());
  }
  out->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  out->mFaces = new aiFace[out->mNumFaces];
  for (unsigned f = 0; f < out->mNumFaces; ++f) {
    aiFace& face = out->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int c = 0; c < 3; ++c) face.mIndices[c] = static_cast<unsigned>(mesh.triangles[f][c]);
  }
  return scene;
}

}  // namespace

core::Status WriteMesh(const std::string& path, const core::TriangleMesh& mesh) {
  static const std::map<std::string, std::string> kFormats = {
      {".obj", "obj"}, {".stl", "stlb"}, {".ply", "ply"}, {".gltf", "gltf2"}, {".glb", "glb2"}};
  const auto format = kFormats.find(std::filesystem::path(path).extension().string());
  if (format == kFormats.end())
    return core::InvalidArgument("cannot write a mesh as " + path +
                                 " (use .obj, .stl, .ply, .gltf or .glb)");
  if (mesh.vertices.empty() || mesh.triangles.empty())
    return core::InvalidArgument("refusing to write an empty mesh to " + path);
  const std::unique_ptr<aiScene> scene = ToScene(mesh);
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), format->second, path) != aiReturn_SUCCESS)
    return core::Internal("cannot write mesh " + path + ": " + exporter.GetErrorString());
  return core::Status::Ok();
}

}  // namespace affordance::mesh
