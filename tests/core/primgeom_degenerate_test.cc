// ComputePrimGeom on degenerate input: errors as values, never a crash, sensible measures.
#include <gtest/gtest.h>

#include <limits>

#include "core/primgeom/convex_hull.h"
#include "core/primgeom/primgeom.h"

namespace affordance::core {
namespace {

PrimGeomConfig Permissive() {
  PrimGeomConfig c;
  c.min_cluster_points = 1;
  c.min_primitive_points = 1;
  return c;
}

void ExpectFinite(const std::vector<Primitive>& primitives) {
  for (const Primitive& p : primitives) {
    for (float c : p.coefficients) EXPECT_TRUE(std::isfinite(c));
    EXPECT_TRUE(std::isfinite(p.area_m2) && p.area_m2 >= 0);
    EXPECT_TRUE(std::isfinite(p.volume_m3) && p.volume_m3 >= 0);
    EXPECT_TRUE(p.centroid.allFinite());
    EXPECT_FALSE(p.points.empty());
  }
}

TEST(PrimGeomDegenerate, EmptyCloudIsInvalidArgument) {
  const auto result = ComputePrimGeom({}, PrimGeomConfig{});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), StatusCode::kInvalidArgument);
}

TEST(PrimGeomDegenerate, OnlyNonFinitePointsIsInvalidArgument) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto result = ComputePrimGeom({Point(nan, 0, 1), Point(0, INFINITY, 1)}, Permissive());
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), StatusCode::kInvalidArgument);
}

TEST(PrimGeomDegenerate, BadSettingsAreInvalidArgument) {
  const Points cloud(10, Point(0, 0, 1));
  std::vector<PrimGeomConfig> bad(6, Permissive());
  bad[0].cluster_tolerance_m = 0;
  bad[1].min_cluster_points = 0;
  bad[2].max_cluster_points = 0;
  bad[3].ransac_iterations = 0;
  bad[4].distance_threshold_m = -1;
  bad[5].normal_distance_weight = 2;
  for (const auto& config : bad) {
    const auto result = ComputePrimGeom(cloud, config);
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.status().code(), StatusCode::kInvalidArgument);
  }
}

TEST(PrimGeomDegenerate, SinglePointAndEqualPointsGiveNoPrimitive) {
  for (int n : {1, 2, 50, 400}) {
    const auto result = ComputePrimGeom(Points(n, Point(0.3f, -0.2f, 1.1f)), Permissive());
    ASSERT_TRUE(result.ok()) << result.status().ToString();
    EXPECT_TRUE(result->empty()) << n << " equal points fit no primitive";
  }
}

TEST(PrimGeomDegenerate, CollinearPointsNeverCrash) {
  Points line;
  for (int i = 0; i < 400; ++i) line.push_back(Point(0.005f * i, 0.002f * i, 1.0f));
  const auto result = ComputePrimGeom(line, Permissive());
  ASSERT_TRUE(result.ok());
  ExpectFinite(*result);
  for (const Primitive& p : *result) {
    EXPECT_EQ(p.volume_m3, 0.f);
    EXPECT_EQ(p.area_m2, 0.f);
  }
}

TEST(PrimGeomDegenerate, ExactlyPlanarGridIsAPlaneWithZeroVolume) {
  Points grid;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 20; ++j) grid.push_back(Point(0.01f * i, 0.01f * j, 1.0f));
  }
  const auto result = ComputePrimGeom(grid, PrimGeomConfig{});
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result->size(), 1u);
  const Primitive& p = result->front();
  EXPECT_EQ(p.type, PrimitiveType::kPlane);
  EXPECT_EQ(p.inliers, 600);
  EXPECT_EQ(p.volume_m3, 0.f);
  EXPECT_NEAR(p.area_m2, 0.29f * 0.19f, 1e-4f);  // the grid's hull
  EXPECT_NEAR(p.extent_m(0), 0.29f, 1e-4f);
  EXPECT_NEAR(p.extent_m(1), 0.19f, 1e-4f);
  EXPECT_NEAR(p.extent_m(2), 0.f, 1e-5f);
}

TEST(PrimGeomDegenerate, HugeCoordinatesNeverCrash) {
  Points far;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) far.push_back(Point(1e7f + 0.01f * i, -1e7f + 0.01f * j, 1e7f));
  }
  far.push_back(Point(3e38f, -3e38f, 3e38f));
  const auto result = ComputePrimGeom(far, Permissive());
  ASSERT_TRUE(result.ok());
  ExpectFinite(*result);
}

TEST(PrimGeomDegenerate, TooSmallClustersGiveAnEmptyList) {
  Points two_blobs;
  for (int i = 0; i < 100; ++i) two_blobs.push_back(Point(0.001f * (i % 10), 0.001f * (i / 10), 1));
  const auto result = ComputePrimGeom(two_blobs, StudyPrimGeomConfig());  // min 300 points
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result->empty());
}

TEST(PrimGeomDegenerate, HullOfFewOrFlatPointsIsZeroOrFlatLimit) {
  EXPECT_EQ(primgeom::ConvexHull3D({}).area_m2, 0.f);
  EXPECT_EQ(primgeom::ConvexHull3D({Point(0, 0, 0), Point(1, 0, 0)}).volume_m3, 0.f);
  const Points triangle{Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0)};
  EXPECT_EQ(primgeom::ConvexHull3D(triangle).volume_m3, 0.f);
  EXPECT_NEAR(primgeom::ConvexHull3D(triangle).area_m2, 1.f, 1e-5f);  // both sides of 0.5
  EXPECT_NEAR(primgeom::PlanarHullArea(triangle, Point(0, 0, 1)), 0.5f, 1e-5f);
  EXPECT_EQ(primgeom::PlanarHullArea(triangle, Point(1, 0, 0)), 0.f);  // projects on a line
}

}  // namespace
}  // namespace affordance::core
