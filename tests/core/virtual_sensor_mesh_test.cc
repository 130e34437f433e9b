// Mesh validation and the primitive models.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/virtual_sensor/primitive_meshes.h"
#include "core/virtual_sensor/triangle_mesh.h"

namespace affordance::core {
namespace {

// Signed volume of a closed mesh (divergence theorem): positive when faces point outwards.
double Volume(const TriangleMesh& mesh) {
  double v = 0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    v += mesh.vertices[t[0]].cast<double>().dot(
             mesh.vertices[t[1]].cast<double>().cross(mesh.vertices[t[2]].cast<double>())) /
         6;
  return v;
}

TEST(PrimitiveMeshTest, BoxAndCylinderAreClosedOutwardSurfacesOfTheirSize) {
  const TriangleMesh box = MakeBox({0.3f, 0.2f, 0.1f});
  EXPECT_TRUE(ValidateMesh(box).ok());
  EXPECT_NEAR(Volume(box), 0.3 * 0.2 * 0.1, 1e-6);
  EXPECT_TRUE(Bounds(box).min.isApprox(Eigen::Vector3f(-0.15f, -0.1f, 0)));
  const TriangleMesh cylinder = MakeCylinder(0.1f, 0.2f, 256);
  EXPECT_TRUE(ValidateMesh(cylinder).ok());
  EXPECT_NEAR(Volume(cylinder), M_PI * 0.05 * 0.05 * 0.2, 1e-5);
}

TEST(PrimitiveMeshTest, SubdivisionKeepsTheSurfaceClosedAndQuadruplesTriangles) {
  const TriangleMesh box = MakeBox({0.3f, 0.2f, 0.1f});
  const TriangleMesh fine = Subdivide(box, 3);
  EXPECT_EQ(fine.triangles.size(), box.triangles.size() * 64);
  EXPECT_NEAR(Volume(fine), Volume(box), 1e-7);
  EXPECT_TRUE(Bounds(fine).min.isApprox(Bounds(box).min));
  EXPECT_TRUE(Bounds(fine).max.isApprox(Bounds(box).max));
  EXPECT_TRUE(ValidateMesh(fine).ok()) << "shared midpoints: no cracks, no non-manifold edges";
  // Closed: every edge is used by exactly two triangles (Euler: V - E + F = 2).
  EXPECT_EQ(fine.vertices.size() - fine.triangles.size() * 3 / 2 + fine.triangles.size(), 2u);
}

// Closed: every edge is used by exactly two triangles (Euler: V - E + F = 2 for a sphere-like
// surface, E = 3 F / 2).
bool ClosedLikeASphere(const TriangleMesh& mesh) {
  return mesh.vertices.size() + mesh.triangles.size() - mesh.triangles.size() * 3 / 2 == 2;
}

TEST(PrimitiveMeshTest, PotIsAClosedOpenTopShellWithThePappusVolume) {
  const float d = 0.2f, h = 0.1f, wall = 0.005f;
  const int segments = 512;
  const TriangleMesh pot = MakePot(d, h, wall, segments);
  EXPECT_TRUE(ValidateMesh(pot).ok());
  EXPECT_TRUE(ClosedLikeASphere(pot));
  // The walls' and floor's volume, times the area of a regular polygon against its circle.
  const double r = d / 2, shell = M_PI * (r * r * h - (r - wall) * (r - wall) * (h - wall));
  const double polygon = segments * std::sin(2 * M_PI / segments) / (2 * M_PI);
  EXPECT_NEAR(Volume(pot), shell * polygon, 1e-9);
  EXPECT_TRUE(Bounds(pot).min.isApprox(Eigen::Vector3f(-0.1f, -0.1f, 0), 1e-5f));
  EXPECT_NEAR(Bounds(pot).max.z(), h, 1e-7);
  // Open: the lowest vertex on the axis above the floor is the inside floor, at `wall`.
  float inside_floor = h;
  for (const Eigen::Vector3f& v : pot.vertices)
    if (v.head<2>().norm() < 1e-7f && v.z() > 0) inside_floor = std::min(inside_floor, v.z());
  EXPECT_NEAR(inside_floor, wall, 1e-7);
}

TEST(PrimitiveMeshTest, BowlIsAClosedShellOfItsSizeOpenAtTheTop) {
  const float d = 0.16f, h = 0.07f, wall = 0.004f;
  const TriangleMesh bowl = MakeBowl(d, h, wall);
  EXPECT_TRUE(ValidateMesh(bowl).ok());
  EXPECT_TRUE(ClosedLikeASphere(bowl));
  const MeshBounds b = Bounds(bowl);
  EXPECT_NEAR(b.size().x(), d, 1e-5);
  EXPECT_NEAR(b.size().z(), h, 1e-6);
  EXPECT_NEAR(b.min.z(), 0, 1e-7);
  // A shell: outward-facing (positive), far less than the solid it encloses, and the rim (the
  // vertices at the top) is a ring `wall` wide.
  const double volume = Volume(bowl);
  EXPECT_GT(volume, 0);
  EXPECT_LT(volume, 0.25 * M_PI * d * d / 4 * h);
  float rim_inner = d;
  for (const Eigen::Vector3f& v : bowl.vertices)
    if (std::abs(v.z() - h) < 1e-6f) rim_inner = std::min(rim_inner, v.head<2>().norm());
  EXPECT_NEAR(rim_inner, d / 2 - wall, 1e-5);
}

TEST(PrimitiveMeshTest,
     SphereIsClosedWithTheVolumeOfItsPolyhedronAndRestsOnZeroAndMugHasItsHandle) {
  const float d = 0.08f;
  const TriangleMesh sphere = MakeSphere(d, 256);
  EXPECT_TRUE(ValidateMesh(sphere).ok());
  EXPECT_TRUE(ClosedLikeASphere(sphere));
  EXPECT_NEAR(Volume(sphere), M_PI * d * d * d / 6, 1e-3 * M_PI * d * d * d / 6);
  EXPECT_TRUE(Bounds(sphere).min.isApprox(Eigen::Vector3f(-d / 2, -d / 2, 0), 1e-4f));
  EXPECT_NEAR(Bounds(sphere).max.z(), d, 1e-6);

  const float mug_d = 0.08f, h = 0.1f, wall = 0.004f, reach = 0.024f;
  const TriangleMesh mug = MakeMug(mug_d, h, wall, reach);
  const TriangleMesh pot = MakePot(mug_d, h, wall);
  EXPECT_TRUE(ValidateMesh(mug).ok());
  const MeshBounds b = Bounds(mug);
  // The handle's outer face is `reach` beyond the wall on +x, and the handle lies between 20%
  // and 80% of the height; the rest is the pot.
  EXPECT_NEAR(b.max.x(), mug_d / 2 + reach, 1e-6);
  EXPECT_NEAR(b.min.x(), -mug_d / 2, 1e-6);
  EXPECT_NEAR(b.max.z(), h, 1e-6);
  EXPECT_GT(Volume(mug), Volume(pot));
  for (const Eigen::Vector3f& v : mug.vertices) {
    if (v.x() > mug_d / 2 + 1e-6f) {
      EXPECT_TRUE(v.z() >= 0.2f * h - 1e-6f && v.z() <= 0.8f * h + 1e-6f);
    }
  }
}

TEST(PrimitiveMeshTest, LatheOfARectangleIsTheCylinder) {
  const TriangleMesh lathe = MakeLathe({{0, 0}, {0.05f, 0}, {0.05f, 0.2f}, {0, 0.2f}}, 256);
  const TriangleMesh cylinder = MakeCylinder(0.1f, 0.2f, 256);
  EXPECT_TRUE(ClosedLikeASphere(lathe));
  EXPECT_EQ(lathe.triangles.size(), cylinder.triangles.size());
  EXPECT_NEAR(Volume(lathe), Volume(cylinder), 1e-9);
}

TEST(ValidateMeshTest, RejectsEmptyNonFiniteOutOfRangeHugeAndSoup) {
  EXPECT_EQ(ValidateMesh({}).code(), StatusCode::kInvalidArgument);
  TriangleMesh nan = MakeBox({0.1f, 0.1f, 0.1f});
  nan.vertices[3].y() = NAN;
  EXPECT_EQ(ValidateMesh(nan).code(), StatusCode::kInvalidArgument);
  EXPECT_NE(ValidateMesh(nan).message().find("vertex 3"), std::string::npos);
  TriangleMesh dangling = MakeBox({0.1f, 0.1f, 0.1f});
  dangling.triangles[0][2] = 8;
  EXPECT_EQ(ValidateMesh(dangling).code(), StatusCode::kInvalidArgument);
  const Status millimetres = ValidateMesh(MakeBox({200.f, 100.f, 150.f}));
  EXPECT_EQ(millimetres.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(millimetres.message().find("0.001"), std::string::npos);
  EXPECT_EQ(ValidateMesh(MakeBox({0.001f, 0.001f, 0.001f})).code(), StatusCode::kInvalidArgument);
  MeshLimits small;
  small.max_triangles = 11;
  EXPECT_EQ(ValidateMesh(MakeBox({0.1f, 0.1f, 0.1f}), small).code(),
            StatusCode::kResourceExhausted);
  // Three triangles on one edge, again and again: a fan of fins, not a surface.
  TriangleMesh fins;
  fins.vertices = {{0, 0, 0}, {0, 0, 0.1f}};
  for (int i = 0; i < 6; ++i) {
    const float a = float(i) * 1.0f;
    fins.vertices.emplace_back(0.1f * std::cos(a), 0.1f * std::sin(a), 0.05f);
    fins.triangles.emplace_back(0, 1, 2 + i);
  }
  EXPECT_EQ(ValidateMesh(fins).code(), StatusCode::kInvalidArgument);
  EXPECT_NE(ValidateMesh(fins).message().find("not a surface"), std::string::npos);
}

TEST(ValidateMeshTest, NormalizePlacementScalesCentresAndRestsOnTheFloor) {
  TriangleMesh mesh = MakeBox({100.f, 60.f, 40.f});
  for (auto& v : mesh.vertices) v += Eigen::Vector3f(500, -20, 30);
  NormalizePlacement(&mesh, 0.001f);
  const MeshBounds b = Bounds(mesh);
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3f(-0.05f, -0.03f, 0), 1e-4f));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3f(0.05f, 0.03f, 0.04f), 1e-4f));
  EXPECT_TRUE(ValidateMesh(mesh).ok());
}

}  // namespace
}  // namespace affordance::core
