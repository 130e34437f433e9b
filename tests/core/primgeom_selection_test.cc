// Type selection: each synthetic primitive gets its own type; a box seen from a corner (three
// faces) becomes planes; the study's settings keep one primitive per cluster; hull measures
// match the geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/primgeom/convex_hull.h"
#include "core/primgeom/primgeom.h"
#include "primgeom_synthetic.h"

namespace affordance::core {
namespace {

using testing::Sampled;
using testing::Sampler;

std::vector<Primitive> RunPrimGeom(const Points& points, const PrimGeomConfig& config) {
  auto result = ComputePrimGeom(points, config);
  EXPECT_TRUE(result.ok()) << result.status().ToString();
  return result.ok() ? *result : std::vector<Primitive>{};
}

// The side of each surface a sensor at the origin sees (normals towards the origin).
Sampled VisibleHalf(const Sampled& s) {
  Sampled out;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (s.normals[i].dot(-s.points[i]) > 0) {
      out.points.push_back(s.points[i]);
      out.normals.push_back(s.normals[i]);
    }
  }
  return out;
}

TEST(PrimGeomSelection, PlaneIsAPlane) {
  Sampler sampler(11);
  Sampled s;
  sampler.Plane(Point(-0.15f, -0.1f, 1.0f), Point(1, 0, 0), Point(0, 0.8f, 0.6f), 0.3f, 0.2f, 1200,
                &s);
  for (const auto& config : {PrimGeomConfig{}, StudyPrimGeomConfig()}) {
    const auto primitives = RunPrimGeom(s.points, config);
    ASSERT_EQ(primitives.size(), 1u);
    EXPECT_EQ(primitives[0].type, PrimitiveType::kPlane);
    EXPECT_NEAR(primitives[0].area_m2, 0.06f, 0.006f);  // 0.3 x 0.2 m
    EXPECT_EQ(primitives[0].radius(), 0.f);
  }
}

TEST(PrimGeomSelection, SphereIsASphere) {
  Sampler sampler(12, 0.001f);
  Sampled full;
  sampler.Sphere(Point(0.05f, 0, 0.9f), 0.1f, 3000, &full);
  const Sampled s = VisibleHalf(full);
  const auto primitives = RunPrimGeom(s.points, PrimGeomConfig{});
  ASSERT_GE(primitives.size(), 1u);
  EXPECT_EQ(primitives[0].type, PrimitiveType::kSphere);
  EXPECT_NEAR(primitives[0].radius(), 0.1f, 0.01f);
}

TEST(PrimGeomSelection, CylinderIsACylinder) {
  Sampler sampler(13, 0.001f);
  Sampled full;
  sampler.Cylinder(Point(0, -0.1f, 0.9f), Point(0, 1, 0), 0.05f, 0.2f, 0,
                   static_cast<float>(2 * M_PI), 3000, &full);
  const Sampled s = VisibleHalf(full);
  const auto primitives = RunPrimGeom(s.points, PrimGeomConfig{});
  ASSERT_GE(primitives.size(), 1u);
  EXPECT_EQ(primitives[0].type, PrimitiveType::kCylinder);
  EXPECT_NEAR(primitives[0].radius(), 0.05f, 0.006f);
  // The study's rule (most inliers, Euclidean sphere) may pick a large sphere here, but never
  // one beyond the sanity limit.
  const auto study = RunPrimGeom(s.points, StudyPrimGeomConfig());
  ASSERT_EQ(study.size(), 1u);
  EXPECT_LE(study[0].radius(), StudyPrimGeomConfig().max_radius_m);
}

TEST(PrimGeomSelection, ConeIsACone) {
  Sampler sampler(14, 0.001f);
  Sampled full;
  sampler.Cone(Point(0, -0.15f, 0.9f), Point(0, 1, 0), 0.45f, 0.05f, 0.3f, 4000, &full);
  const Sampled s = VisibleHalf(full);
  const auto primitives = RunPrimGeom(s.points, PrimGeomConfig{});
  ASSERT_GE(primitives.size(), 1u);
  EXPECT_EQ(primitives[0].type, PrimitiveType::kCone);
  EXPECT_NEAR(primitives[0].coefficients[6], 0.45f, 0.05f);
}

// A 0.3 x 0.2 x 0.15 m box seen from a corner: three faces.
Sampled CornerViewBox(Sampler* sampler) {
  Sampled s;
  const Point corner(-0.05f, 0.05f, 0.8f);  // nearest corner
  const Point x = Point(1, 0, 1).normalized(), y = Point(0, -1, 0),
              z = Point(-1, 0, 1).normalized();
  sampler->Plane(corner, x, z, 0.3f, 0.2f, 1500, &s);   // front-left face
  sampler->Plane(corner, y, x, 0.15f, 0.3f, 1100, &s);  // top face (y up is -y in camera)
  sampler->Plane(corner, y, z, 0.15f, 0.2f, 800, &s);   // front-right face
  return s;
}

TEST(PrimGeomSelection, BoxFromACornerIsThreePlanes) {
  Sampler sampler(15, 0.001f);
  const Sampled box = CornerViewBox(&sampler);
  const auto primitives = RunPrimGeom(box.points, PrimGeomConfig{});
  ASSERT_EQ(primitives.size(), 3u);
  for (const Primitive& p : primitives) EXPECT_EQ(p.type, PrimitiveType::kPlane);
  // The three normals are mutually orthogonal.
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const Point a(primitives[i].coefficients[0], primitives[i].coefficients[1],
                    primitives[i].coefficients[2]);
      const Point b(primitives[j].coefficients[0], primitives[j].coefficients[1],
                    primitives[j].coefficients[2]);
      EXPECT_LT(std::abs(a.dot(b)), 0.05f);
    }
  }
  std::vector<float> areas;
  for (const Primitive& p : primitives) areas.push_back(p.area_m2);
  std::sort(areas.rbegin(), areas.rend());
  EXPECT_NEAR(areas[0], 0.06f, 0.01f);
  EXPECT_NEAR(areas[1], 0.045f, 0.01f);
  EXPECT_NEAR(areas[2], 0.03f, 0.01f);
}

TEST(PrimGeomSelection, StudySettingsGiveOnePrimitivePerClusterWithTheClusterPoints) {
  Sampler sampler(15, 0.001f);
  const Sampled box = CornerViewBox(&sampler);
  const auto primitives = RunPrimGeom(box.points, StudyPrimGeomConfig());
  ASSERT_EQ(primitives.size(), 1u);
  EXPECT_EQ(primitives[0].points.size(), box.points.size());
  EXPECT_GT(primitives[0].volume_m3, 0.f);
}

TEST(PrimGeomSelection, SeparateObjectsAreSeparateClustersLargestFirst) {
  Sampler sampler(16);
  Sampled s;
  sampler.Plane(Point(-0.4f, 0, 1), Point(1, 0, 0), Point(0, 1, 0), 0.2f, 0.2f, 800, &s);
  sampler.Plane(Point(0.1f, 0, 1), Point(1, 0, 0), Point(0, 1, 0), 0.2f, 0.2f, 500, &s);
  const auto primitives = RunPrimGeom(s.points, StudyPrimGeomConfig());
  ASSERT_EQ(primitives.size(), 2u);
  EXPECT_EQ(primitives[0].points.size(), 800u);
  EXPECT_EQ(primitives[1].points.size(), 500u);
  EXPECT_LT(primitives[0].centroid.x(), 0.f);
}

TEST(PrimGeomSelection, DeterministicForAGivenSeed) {
  Sampler sampler(17);
  const Sampled box = CornerViewBox(&sampler);
  const auto a = RunPrimGeom(box.points, PrimGeomConfig{});
  const auto b = RunPrimGeom(box.points, PrimGeomConfig{});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].coefficients, b[i].coefficients);
    EXPECT_EQ(a[i].inliers, b[i].inliers);
  }
}

TEST(PrimGeomSelection, HullOfAUnitCubeCorners) {
  Points cube;
  for (int i = 0; i < 8; ++i) cube.push_back(Point(i & 1, (i >> 1) & 1, (i >> 2) & 1) * 0.1f);
  cube.push_back(Point(0.05f, 0.05f, 0.05f));  // interior
  const auto hull = primgeom::ConvexHull3D(cube);
  EXPECT_NEAR(hull.volume_m3, 0.001f, 1e-6f);
  EXPECT_NEAR(hull.area_m2, 0.06f, 1e-5f);
}

}  // namespace
}  // namespace affordance::core
