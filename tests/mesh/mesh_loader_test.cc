// Mesh files through assimp: formats, units and up axis, and the bad meshes rejected with a
// clear error.
#include "mesh/mesh_loader.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/virtual_sensor/primitive_meshes.h"
#include "mesh/mesh_writer.h"

namespace affordance::mesh {
namespace {

const std::string kDir = std::string(TEST_DATA_DIR) + "/mesh/";

void ExpectBounds(const core::TriangleMesh& mesh, const Eigen::Vector3f& min,
                  const Eigen::Vector3f& max) {
  const core::MeshBounds b = core::Bounds(mesh);
  EXPECT_TRUE(b.min.isApprox(min, 1e-5f)) << b.min.transpose();
  EXPECT_TRUE(b.max.isApprox(max, 1e-5f)) << b.max.transpose();
}

TEST(MeshLoaderTest, ReadsObjQuadsAsTriangles) {
  auto mesh = LoadMesh(kDir + "box_quads.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_EQ(mesh->triangles.size(), 12u);
  EXPECT_EQ(mesh->vertices.size(), 8u);
  ExpectBounds(*mesh, {-0.1f, -0.05f, 0}, {0.1f, 0.05f, 0.05f});
}

TEST(MeshLoaderTest, ScaleAndUpAxisBringAMillimetreYUpStlToMetresZUp) {
  MeshLoadOptions options;
  options.scale = 0.001f;
  options.y_up = true;
  auto mesh = LoadMesh(kDir + "box_mm_yup.stl", options);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_EQ(mesh->triangles.size(), 12u);
  EXPECT_EQ(mesh->vertices.size(), 8u) << "identical STL corners are joined";
  ExpectBounds(*mesh, {-0.1f, -0.05f, 0}, {0.1f, 0.05f, 0.05f});
  // Without the scale the same file is 200 m across: a clear error naming the fix.
  options.scale = 1;
  auto unscaled = LoadMesh(kDir + "box_mm_yup.stl", options);
  EXPECT_EQ(unscaled.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(unscaled.status().message().find("0.001"), std::string::npos);
}

TEST(MeshLoaderTest, ReadsOffAndPlyWithFaces) {
  for (const char* file : {"tetra.off", "tetra_faces.ply"}) {
    auto mesh = LoadMesh(kDir + file);
    ASSERT_TRUE(mesh.ok()) << file << ": " << mesh.status().ToString();
    EXPECT_EQ(mesh->triangles.size(), 4u) << file;
    ExpectBounds(*mesh, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  }
}

TEST(MeshLoaderTest, TellsMeshFilesFromPointClouds) {
  EXPECT_TRUE(IsMeshFile(kDir + "box_quads.obj"));
  EXPECT_TRUE(IsMeshFile("model.GLB"));
  EXPECT_TRUE(IsMeshFile(kDir + "tetra_faces.ply"));
  EXPECT_FALSE(IsMeshFile(kDir + "bad_points_only.ply"));
  EXPECT_FALSE(IsMeshFile(std::string(TEST_DATA_DIR) + "/osd_sample/learn9_obj1.pcd"));
}

TEST(MeshLoaderTest, RejectsBadMeshesWithAClearError) {
  const struct {
    const char* file;
    const char* says;
  } bad[] = {
      {"bad_empty.obj", "cannot read mesh"},     {"bad_nan_vertex.obj", "not finite"},
      {"bad_fins.obj", "not a surface"},         {"bad_millimetres.obj", "scale 0.001"},
      {"bad_index.obj", "cannot read mesh"},     {"bad_index.ply", "cannot read mesh"},
      {"bad_truncated.ply", "cannot read mesh"}, {"bad_points_only.ply", "cannot read mesh"},
      {"bad_magic_case.ply", "'ply' magic"},
  };
  for (const auto& b : bad) {
    auto mesh = LoadMesh(kDir + b.file);
    ASSERT_FALSE(mesh.ok()) << b.file;
    EXPECT_EQ(mesh.status().code(), core::StatusCode::kInvalidArgument) << b.file;
    EXPECT_NE(mesh.status().message().find(b.says), std::string::npos)
        << b.file << ": " << mesh.status().message();
  }
  // Headers declaring two billion vertices in a few bytes: rejected before assimp allocates.
  EXPECT_EQ(LoadMesh(kDir + "bad_huge_count.ply").status().code(),
            core::StatusCode::kResourceExhausted);
  EXPECT_EQ(LoadMesh(kDir + "bad_huge_count.off").status().code(),
            core::StatusCode::kResourceExhausted);
  // Counts glued to the magic, and counts behind comments and a dimension: assimp's OFF reader
  // reads both (the first made it allocate 32 GB; found by fuzz_mesh_loader).
  for (const char* file : {"bad_glued_count.off", "bad_commented_count.off"}) {
    const auto status = LoadMesh(kDir + file).status();
    EXPECT_EQ(status.code(), core::StatusCode::kResourceExhausted) << file;
    EXPECT_NE(status.message().find("more than the limits"), std::string::npos) << status.message();
  }
  MeshLoadOptions roomy;
  roomy.limits.max_vertices = 100000000;
  roomy.limits.max_triangles = 100000000;
  const auto too_small = LoadMesh(kDir + "bad_commented_count.off", roomy).status();
  EXPECT_EQ(too_small.code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(too_small.message().find("bytes can hold"), std::string::npos) << too_small.message();
  // The same OFF bytes named .obj: assimp falls back to reading them as OFF.
  EXPECT_EQ(LoadMesh(kDir + "bad_huge_count_off_in.obj").status().code(),
            core::StatusCode::kResourceExhausted);
  EXPECT_EQ(LoadMesh(kDir + "absent.obj").status().code(), core::StatusCode::kNotFound);
  // The malformed PLY that assimp's PLY reader loops on, named .obj: only the OBJ reader sees it.
  const std::string renamed = ::testing::TempDir() + "bad_magic_case_in.obj";
  std::filesystem::copy_file(kDir + "bad_magic_case.ply", renamed,
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(LoadMesh(renamed).status().code(), core::StatusCode::kInvalidArgument);
  const std::string unknown = ::testing::TempDir() + "tetra.unknownformat";
  std::filesystem::copy_file(kDir + "tetra.off", unknown,
                             std::filesystem::copy_options::overwrite_existing);
  auto no_reader = LoadMesh(unknown);
  EXPECT_EQ(no_reader.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(no_reader.status().message().find("no mesh reader"), std::string::npos)
      << no_reader.status().message();
  MeshLoadOptions tiny;
  tiny.max_file_bytes = 100;
  EXPECT_EQ(LoadMesh(kDir + "box_mm_yup.stl", tiny).status().code(),
            core::StatusCode::kResourceExhausted);
  MeshLoadOptions few;
  few.limits.max_triangles = 3;
  EXPECT_EQ(LoadMesh(kDir + "box_quads.obj", few).status().code(),
            core::StatusCode::kResourceExhausted);
  MeshLoadOptions zero;
  zero.scale = 0;
  EXPECT_EQ(LoadMesh(kDir + "box_quads.obj", zero).status().code(),
            core::StatusCode::kInvalidArgument);
}

TEST(MeshWriterTest, WrittenMeshesReadBackTheSame) {
  const core::TriangleMesh cylinder = core::MakeCylinder(0.07f, 0.12f, 24);
  const auto dir = std::filesystem::temp_directory_path() / "affordance_mesh_writer_test";
  std::filesystem::create_directories(dir);
  for (const char* ext : {".obj", ".stl", ".ply", ".glb"}) {
    const std::string path = (dir / (std::string("cylinder") + ext)).string();
    ASSERT_TRUE(WriteMesh(path, cylinder).ok()) << ext;
    auto back = LoadMesh(path);
    ASSERT_TRUE(back.ok()) << ext << ": " << back.status().ToString();
    EXPECT_EQ(back->triangles.size(), cylinder.triangles.size()) << ext;
    const core::MeshBounds a = core::Bounds(cylinder), b = core::Bounds(*back);
    EXPECT_TRUE(a.min.isApprox(b.min, 1e-4f) && a.max.isApprox(b.max, 1e-4f)) << ext;
  }
  EXPECT_EQ(WriteMesh((dir / "cylinder.xyz").string(), cylinder).code(),
            core::StatusCode::kInvalidArgument);
  EXPECT_EQ(WriteMesh((dir / "empty.obj").string(), {}).code(), core::StatusCode::kInvalidArgument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace affordance::mesh
