// The rasteriser against the per-pixel ray caster, a rendered box's cloud against the box, and
// the view sampling against its configured ranges.
#include <gtest/gtest.h>

#include <cmath>

#include "core/virtual_sensor/mesh_views.h"
#include "core/virtual_sensor/primitive_meshes.h"
#include "core/virtual_sensor/rasterizer.h"
#include "core/virtual_sensor/ray_caster.h"
#include "core/virtual_sensor/view_sampling.h"

namespace affordance::core {
namespace {

TEST(RasterizerTest, AgreesWithTheRayCasterOnAScene) {
  // 2000 segments: sliver triangles far below a pixel on the caps.
  const TriangleMesh cylinder = MakeCylinder(0.08f, 0.12f, 2000);
  const TriangleMesh box = MakeBox({0.2f, 0.1f, 0.15f});
  Eigen::Isometry3f box_pose = Eigen::Isometry3f::Identity();
  box_pose.translation() = Eigen::Vector3f(0.12f, 0.05f, 0);
  box_pose.rotate(Eigen::AngleAxisf(0.4f, Eigen::Vector3f::UnitZ()));
  const std::vector<PlacedMesh> scene{{&cylinder, Eigen::Isometry3f::Identity(), 1},
                                      {&box, box_pose, 2}};
  const Eigen::Isometry3f camera = LookAt({0.7f, -0.3f, 0.5f}, {0.05f, 0.02f, 0.06f});
  const CameraIntrinsics k = CameraIntrinsics::KinectV1();
  DepthRender raster, rays;
  Rasterize(scene, camera, k, {}, &raster);
  RayCast(scene, camera, k, {}, &rays);
  std::size_t hit = 0, both = 0, depth_off = 0, id_off = 0;
  for (std::size_t i = 0; i < raster.depth.size(); ++i) {
    const bool a = raster.face[i] >= 0, b = rays.face[i] >= 0;
    hit += a || b;
    if (!(a && b)) continue;
    ++both;
    depth_off += std::abs(raster.depth[i] - rays.depth[i]) > 1e-4f;
    id_off += raster.face_id[raster.face[i]] != rays.face_id[rays.face[i]];
  }
  ASSERT_GT(hit, 10000u);
  // Silhouettes may differ by a pixel where a centre lies on an edge; nothing else.
  EXPECT_GT(both, hit * 99 / 100);
  EXPECT_LT(depth_off, both / 200);
  EXPECT_LT(id_off, both / 200);
}

TEST(RasterizerTest, PerTriangleTraversalDrawsWhatTheRowTraversalDraws) {
  // Slivers of every orientation (a cylinder's side: taller than wide, walked by columns; its cap
  // fans: any direction) and a finely subdivided box whose triangles cover a pixel or two
  // (tested centre by centre), seen from two poses: the chosen traversal must give the general
  // row-by-row path's render exactly, pixel for pixel.
  const TriangleMesh cylinder = MakeCylinder(0.1f, 0.14f, 3000);
  const TriangleMesh box = Subdivide(MakeBox({0.12f, 0.1f, 0.08f}), 5);
  Eigen::Isometry3f box_pose = Eigen::Isometry3f::Identity();
  box_pose.translation() = Eigen::Vector3f(0.13f, 0.04f, 0);
  box_pose.rotate(Eigen::AngleAxisf(0.7f, Eigen::Vector3f::UnitZ()));
  const std::vector<PlacedMesh> scene{{&cylinder, Eigen::Isometry3f::Identity(), 1},
                                      {&box, box_pose, 2}};
  const CameraIntrinsics k = CameraIntrinsics::KinectV1();
  for (const Eigen::Isometry3f& camera : {LookAt({0.6f, -0.4f, 0.45f}, {0.05f, 0.02f, 0.05f}),
                                          LookAt({-0.2f, 0.7f, 0.3f}, {0.0f, 0.0f, 0.07f})}) {
    DepthRender fastest, rows;
    Rasterize(scene, camera, k, {}, &fastest, RasterTraversal::kFastest);
    Rasterize(scene, camera, k, {}, &rows, RasterTraversal::kRows);
    std::size_t hit = 0, face_off = 0, depth_off = 0;
    for (std::size_t i = 0; i < rows.depth.size(); ++i) {
      hit += rows.face[i] >= 0;
      face_off += fastest.face[i] != rows.face[i];
      depth_off += !(fastest.depth[i] == rows.depth[i] ||
                     (std::isinf(fastest.depth[i]) && std::isinf(rows.depth[i])));
    }
    ASSERT_GT(hit, 10000u);
    EXPECT_EQ(face_off, 0u);
    EXPECT_EQ(depth_off, 0u);
  }
}

TEST(RasterizerTest, CullsNothingBehindTheCameraAndLeavesEmptyPixelsEmpty) {
  const TriangleMesh box = MakeBox({0.2f, 0.2f, 0.2f});
  DepthRender render;
  Eigen::Isometry3f behind = Eigen::Isometry3f::Identity();
  behind.translation() = Eigen::Vector3f(0, 0, -1);
  Rasterize({{&box, behind, 1}}, Eigen::Isometry3f::Identity(), {}, {}, &render);
  for (float z : render.depth) ASSERT_TRUE(std::isinf(z));
}

TEST(MeshViewsTest, RenderedBoxCloudHasTheBoxExtents) {
  const Eigen::Vector3f size(0.24f, 0.12f, 0.16f);
  const TriangleMesh box = MakeBox(size);
  MeshViewsConfig config;
  config.views.views_per_mesh = 4;
  auto views = RenderMeshViews(box, config, 3);
  ASSERT_TRUE(views.ok()) << views.status().ToString();
  ASSERT_EQ(views->size(), 4u);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const MeshView& view : *views) {
    EXPECT_GT(view.cloud.size(), 2000u);
    EXPECT_EQ(view.cloud.height, 1u);
    const Eigen::Isometry3f mesh_from_camera = view.camera_from_mesh.inverse();
    Eigen::Vector3f vlo = Eigen::Vector3f::Constant(1e9f), vhi = -vlo;
    for (const Point& p : view.cloud.points) {
      const Eigen::Vector3f q = mesh_from_camera * p;
      vlo = vlo.cwiseMin(q);
      vhi = vhi.cwiseMax(q);
    }
    // Every view sees the top face whole: full x and y extents, and the sides reach the bottom.
    EXPECT_NEAR(vhi.x() - vlo.x(), size.x(), 0.01f);
    EXPECT_NEAR(vhi.y() - vlo.y(), size.y(), 0.01f);
    EXPECT_NEAR(vhi.z(), size.z(), 0.01f);
    lo = lo.cwiseMin(vlo);
    hi = hi.cwiseMax(vhi);
  }
  EXPECT_NEAR(lo.x(), -size.x() / 2, 0.01f);
  EXPECT_NEAR(hi.x(), size.x() / 2, 0.01f);
  EXPECT_NEAR(lo.y(), -size.y() / 2, 0.01f);
  EXPECT_NEAR(hi.y(), size.y() / 2, 0.01f);
  EXPECT_NEAR(lo.z(), 0, 0.01f);
  EXPECT_NEAR(hi.z(), size.z(), 0.01f);
}

TEST(MeshViewsTest, DeterministicForASeed) {
  const TriangleMesh cylinder = MakeCylinder(0.07f, 0.11f);
  MeshViewsConfig config;
  config.views.views_per_mesh = 3;
  auto a = RenderMeshViews(cylinder, config, 5), b = RenderMeshViews(cylinder, config, 5),
       c = RenderMeshViews(cylinder, config, 6);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->size(), b->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ((*a)[i].cloud.points, (*b)[i].cloud.points);
    EXPECT_TRUE((*a)[i].camera_from_mesh.isApprox((*b)[i].camera_from_mesh));
  }
  EXPECT_FALSE((*a)[0].camera_from_mesh.isApprox((*c)[0].camera_from_mesh));
}

TEST(MeshViewsTest, RejectsBadMeshesAndConfigurations) {
  MeshViewsConfig config;
  EXPECT_EQ(RenderMeshViews(TriangleMesh{}, config, 1).status().code(),
            StatusCode::kInvalidArgument);
  config.views.views_per_mesh = 0;
  EXPECT_EQ(RenderMeshViews(MakeBox({0.1f, 0.1f, 0.1f}), config, 1).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(ViewSamplingTest, TabletopAndFurnitureViewsStayInTheirRangesAndSeeTheObject) {
  ViewSamplingConfig config;
  config.views_per_mesh = 16;
  const CameraIntrinsics k = CameraIntrinsics::KinectV1();
  for (const Eigen::Vector3f& size :
       {Eigen::Vector3f(0.2f, 0.1f, 0.15f), Eigen::Vector3f(0.8f, 0.5f, 1.8f)}) {
    const MeshBounds bounds = Bounds(MakeBox(size));
    const bool furniture = size.z() >= config.furniture_min_height_m;
    const ViewRange& range = furniture ? config.furniture : config.tabletop;
    auto views = SampleViews(bounds, config, 9);
    ASSERT_TRUE(views.ok());
    ASSERT_EQ(views->size(), 16u);
    double azimuth_sum_x = 0, azimuth_sum_y = 0;
    for (const Eigen::Isometry3f& camera_from_world : *views) {
      const Eigen::Vector3f eye = camera_from_world.inverse().translation();
      EXPECT_GE(eye.z(), range.height_min_m - 1e-4f);
      EXPECT_LE(eye.z(), range.height_max_m + 1e-4f);
      const float distance = std::hypot(eye.x(), eye.y());
      EXPECT_GE(distance, range.distance_min_m - 1e-4f);
      EXPECT_LE(distance, range.distance_max_m + 1e-4f);
      azimuth_sum_x += eye.x() / distance;
      azimuth_sum_y += eye.y() / distance;
      const Eigen::Vector3f c = camera_from_world * bounds.centre();
      ASSERT_GT(c.z(), 0);
      // The object's centre stays in the middle half of the image (aim jitter aside).
      EXPECT_NEAR(k.fx * c.x() / c.z() + k.cx, k.cx, 160);
      EXPECT_NEAR(k.fy * c.y() / c.z() + k.cy, k.cy, 120);
      // Image "down" points down in the world, up to the roll jitter.
      EXPECT_LT((camera_from_world.linear().transpose() * Eigen::Vector3f::UnitY()).z(), 0);
    }
    // Spread all around: the mean azimuth direction nearly cancels.
    EXPECT_LT(std::hypot(azimuth_sum_x, azimuth_sum_y), 2.0);
  }
  config.tabletop.height_min_m = 2;
  config.tabletop.height_max_m = 1;
  EXPECT_FALSE(config.Validate().ok());
}

}  // namespace
}  // namespace affordance::core
