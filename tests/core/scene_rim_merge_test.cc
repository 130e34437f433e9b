// RimGroups (core/scene/rim_merge.h) on point sets around a known support plane (z = 0, up +z):
// the outside of a cup's near wall and the inside of its far wall join across their common rim;
// two neighbouring cups' walls and a box beside a cup stay apart. Then SegmentScene on a virtual
// Kinect frame of open containers (core/virtual_sensor), against the frame's ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/scene/rim_merge.h"
#include "tests/core/segmented_points.h"
#include "tests/core/virtual_table_scene.h"

namespace affordance::core::scene_internal {
namespace {

struct Scene : SegmentedPoints {
  // Half a cylinder wall of `radius` about (cx, cy) from angle a0 to a0 + pi, heights z0..z1.
  void AddHalfWall(float cx, float cy, float radius, float a0, float z0, float z1,
                   std::size_t segment) {
    for (int k = 0; k <= 90; ++k) {
      const float a = a0 + static_cast<float>(M_PI) * static_cast<float>(k) / 90;
      for (float z = z0; z <= z1 + 1e-5f; z += 0.005f)
        Add({cx + radius * std::cos(a), cy + radius * std::sin(a), z}, segment);
    }
  }
};

SupportPlane Table() {
  SupportPlane table;
  table.normal = Eigen::Vector3f::UnitZ();
  table.offset = 0;
  return table;
}

constexpr float kPi = static_cast<float>(M_PI);

TEST(RimGroups, TheOutsideOfTheNearWallAndTheInsideOfTheFarWallJoinAcrossTheRim) {
  Scene s;
  s.AddHalfWall(0, 0, 0.05f, -kPi, 0, 0.08f, 0);      // outside, near the sensor (y < 0)
  s.AddHalfWall(0, 0, 0.046f, 0, 0.004f, 0.08f, 1);   // inside of the far wall
  s.AddHalfWall(0.30f, 0, 0.05f, -kPi, 0, 0.08f, 2);  // another cup's outside, far off
  const std::vector<std::uint32_t> group = RimGroups(s.points, s.segments, Table(), {});
  ASSERT_EQ(group.size(), 3u);
  EXPECT_EQ(group[0], group[1]);
  EXPECT_EQ(group[2], 2u);

  // The same two halves with tops 3 cm apart (a shorter inside) are not one rim.
  Scene lower;
  lower.AddHalfWall(0, 0, 0.05f, -kPi, 0, 0.08f, 0);
  lower.AddHalfWall(0, 0, 0.046f, 0, 0.004f, 0.05f, 1);
  EXPECT_NE(RimGroups(lower.points, lower.segments, Table(), {})[1], 0u);
  EXPECT_TRUE(RimGroups(s.points, {}, Table(), {}).empty());
}

TEST(RimGroups, NeighbouringCupsAndABoxBesideACupStayApart) {
  Scene cups;  // two cups touching side by side, their near walls seen
  cups.AddHalfWall(0, 0, 0.05f, -kPi, 0, 0.08f, 0);
  cups.AddHalfWall(0.102f, 0, 0.05f, -kPi, 0, 0.08f, 1);
  const std::vector<std::uint32_t> apart = RimGroups(cups.points, cups.segments, Table(), {});
  EXPECT_NE(apart[0], apart[1]);

  Scene box;  // a cup's near wall and a box as tall beside it, its top and front face
  box.AddHalfWall(0, 0, 0.05f, -kPi, 0, 0.08f, 0);
  for (float x = 0.06f; x <= 0.14f + 1e-5f; x += 0.005f) {
    for (float y = -0.04f; y <= 0.04f + 1e-5f; y += 0.005f) box.Add({x, y, 0.08f}, 1);
    for (float z = 0; z < 0.08f; z += 0.005f) box.Add({x, -0.04f, z}, 1);
  }
  const std::vector<std::uint32_t> group = RimGroups(box.points, box.segments, Table(), {});
  EXPECT_NE(group[0], group[1]);
}

// A bowl and a pot on a table, seen by the virtual Kinect from 0.6 m up and 0.55 m away: each is
// recovered whole with the rim merge, and the merge is what keeps them whole.
TEST(RimGroups, OpenContainersInAVirtualKinectFrameAreRecoveredWhole) {
  const TriangleMesh bowl = MakeBowl(0.17f, 0.07f, 0.004f);
  const TriangleMesh pot = MakePot(0.09f, 0.10f, 0.004f);
  Eigen::Isometry3f bowl_pose = Eigen::Isometry3f::Identity(), pot_pose = bowl_pose;
  bowl_pose.translation() = Eigen::Vector3f(-0.1f, 0, 0);
  pot_pose.translation() = Eigen::Vector3f(0.12f, 0.05f, 0);
  auto cloud = VirtualTableScene({{&bowl, bowl_pose, 2}, {&pot, pot_pose, 3}});
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  const auto score = [&](bool merge_rims) {
    SceneConfig config;
    config.merge_rims = merge_rims;
    return SegmentAndScore(*cloud, config);
  };
  const SegmentationMetrics with = score(true), without = score(false);
  ASSERT_EQ(with.gt_objects, 2);
  EXPECT_EQ(with.recovered, 2);
  EXPECT_EQ(with.over_segmented, 0);
  EXPECT_EQ(with.under_segmented, 0);
  EXPECT_GT(without.over_segmented, 0) << "the insides are cut from the outsides at the rim";
}

}  // namespace
}  // namespace affordance::core::scene_internal
