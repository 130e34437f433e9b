// Generated table-top scenes: every labelled point lies on its own object, stacked objects stand
// on their box, objects occlude each other, the same seed gives the same scene.
#include <gtest/gtest.h>

#include "core/virtual_sensor/tabletop_scene.h"

namespace affordance::core {
namespace {

MeshBounds WorldBounds(const PlacedMesh& placed) {
  TriangleMesh moved = *placed.mesh;
  for (Eigen::Vector3f& v : moved.vertices) v = placed.world_from_mesh * v;
  return Bounds(moved);
}

TEST(TabletopSceneTest, GroundTruthLabelsLieOnTheirObjectsAndStacksRestOnBoxes) {
  TabletopSceneConfig config;
  config.stack_probability = 0.8f;
  int stacked = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    auto scene = GenerateTabletopScene(config, seed);
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    ASSERT_EQ(scene->cloud.width, 640u);
    ASSERT_EQ(scene->cloud.label.size(), scene->cloud.size());
    ASSERT_GE(scene->placed.size(), std::size_t(config.min_objects) + 1);
    EXPECT_EQ(scene->labels.front(), "table");
    const Eigen::Isometry3f world_from_camera = scene->camera_from_world.inverse();
    std::vector<MeshBounds> bounds;
    for (const PlacedMesh& p : scene->placed) bounds.push_back(WorldBounds(p));
    std::vector<int> seen(scene->placed.size() + 1, 0);
    for (std::size_t i = 0; i < scene->cloud.size(); ++i) {
      const std::uint32_t id = scene->cloud.label[i];
      if (id == 0) {
        EXPECT_FALSE(scene->cloud.points[i].allFinite());
        continue;
      }
      ASSERT_LE(id, scene->placed.size());
      ++seen[id];
      const Eigen::Vector3f p = world_from_camera * scene->cloud.points[i];
      const MeshBounds& b = bounds[id - 1];
      const float tolerance = 0.015f;  // noise and edge blur at under a metre
      EXPECT_TRUE((p.array() >= b.min.array() - tolerance).all() &&
                  (p.array() <= b.max.array() + tolerance).all())
          << "point of " << id << " at " << p.transpose();
    }
    EXPECT_GT(seen[1], 10000) << "the table is in view";
    for (std::size_t id = 2; id <= scene->placed.size(); ++id) {
      const int support = scene->resting_on[id - 1];
      EXPECT_NEAR(bounds[id - 1].min.z(), support == 1 ? 0.f : bounds[support - 1].max.z(), 1e-4f);
      if (support > 1) {
        ++stacked;
        EXPECT_EQ(scene->labels[support - 1], "box");
      }
    }
  }
  EXPECT_GT(stacked, 0);
}

TEST(TabletopSceneTest, ObjectsOccludeEachOther) {
  TabletopSceneConfig config;
  config.min_objects = 4;
  config.max_objects = 6;
  int occluded = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    auto scene = GenerateTabletopScene(config, seed);
    ASSERT_TRUE(scene.ok());
    for (std::size_t id = 2; id <= scene->placed.size(); ++id) {
      std::size_t in_scene = 0;
      for (std::uint32_t l : scene->cloud.label) in_scene += l == id;
      // The same object alone, same pose and sensor position, no noise-dependent dropouts.
      auto alone =
          SimulateKinect({scene->placed[id - 1]}, scene->camera_from_world, config.sensor, 1);
      ASSERT_TRUE(alone.ok());
      std::size_t by_itself = 0;
      for (std::uint32_t l : alone->id) by_itself += l == id;
      occluded += in_scene + 200 < by_itself;
    }
  }
  EXPECT_GT(occluded, 0);
}

TEST(TabletopSceneTest, SameSeedSameSceneAndConfigurationIsValidated) {
  const TabletopSceneConfig config;
  auto a = GenerateTabletopScene(config, 42), b = GenerateTabletopScene(config, 42);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->cloud.label, b->cloud.label);
  EXPECT_EQ(a->labels, b->labels);
  TabletopSceneConfig bad;
  bad.min_objects = 4;
  bad.max_objects = 2;
  EXPECT_EQ(GenerateTabletopScene(bad, 1).status().code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.stack_probability = 2;
  EXPECT_FALSE(bad.Validate().ok());
}

}  // namespace
}  // namespace affordance::core
