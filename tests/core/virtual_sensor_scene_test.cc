// Generated table-top scenes: every labelled point lies on its own object, stacked objects stand
// on their box, objects occlude each other, the same seed gives the same scene.
#include <gtest/gtest.h>

#include <map>
#include <string>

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

// Books and cans lying on boxes: flat boxes are as thin as asked; a lying cylinder's axis is
// horizontal, it rests on its box's top, and its length may reach beyond the box.
TEST(TabletopSceneTest, FlatBoxesAndLyingCylindersRestOnTheirBoxes) {
  TabletopSceneConfig config;
  config.min_objects = 6;
  config.max_objects = 10;
  config.stack_probability = 0.8f;
  config.flat_box_probability = 0.5f;
  config.lying_probability = 1.0f;
  int flat = 0, lying = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    auto scene = GenerateTabletopScene(config, seed);
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    for (std::size_t id = 2; id <= scene->placed.size(); ++id) {
      const MeshBounds b = WorldBounds(scene->placed[id - 1]);
      const int support = scene->resting_on[id - 1];
      const float below = support == 1 ? 0.f : WorldBounds(scene->placed[support - 1]).max.z();
      EXPECT_NEAR(b.min.z(), below, 1e-4f) << "object " << id << " rests on " << support;
      const Eigen::Vector3f axis = scene->placed[id - 1].world_from_mesh.linear().col(2);
      if (scene->labels[id - 1] == "box") {
        flat += b.max.z() - b.min.z() <= config.flat_height_max_m + 1e-4f;
      } else if (std::abs(axis.z()) < 1e-4f) {
        ++lying;
        EXPECT_GT(support, 1) << "only stacked cylinders lie";
      }
    }
  }
  EXPECT_GT(flat, 0);
  EXPECT_GT(lying, 0);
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

// Open containers: mugs, pots and bowls with their labels, and balls resting on their container's
// inside floor within its rim; every labelled point still lies on its own object.
TEST(TabletopSceneTest, OpenContainersHoldBallsOnTheirInsideFloor) {
  TabletopSceneConfig config;
  config.min_objects = 4;
  config.container_probability = 1.0f;
  config.contents_probability = 1.0f;
  std::map<std::string, int> kinds;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    auto scene = GenerateTabletopScene(config, seed);
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    const Eigen::Isometry3f world_from_camera = scene->camera_from_world.inverse();
    std::vector<MeshBounds> bounds;
    for (const PlacedMesh& p : scene->placed) bounds.push_back(WorldBounds(p));
    for (std::size_t i = 0; i < scene->cloud.size(); ++i) {
      const std::uint32_t id = scene->cloud.label[i];
      if (id == 0) continue;
      const Eigen::Vector3f p = world_from_camera * scene->cloud.points[i];
      const MeshBounds& b = bounds[id - 1];
      EXPECT_TRUE((p.array() >= b.min.array() - 0.015f).all() &&
                  (p.array() <= b.max.array() + 0.015f).all());
    }
    for (std::size_t k = 1; k < scene->labels.size(); ++k) {
      ++kinds[scene->labels[k]];
      if (scene->labels[k] != "ball") continue;
      const std::size_t container = static_cast<std::size_t>(scene->resting_on[k]) - 1;
      const std::string& holder = scene->labels[container];
      EXPECT_TRUE(holder == "mug" || holder == "pot" || holder == "bowl") << holder;
      const MeshBounds& ball = bounds[k];
      const MeshBounds& outer = bounds[container];
      EXPECT_NEAR(ball.min.z(), outer.min.z() + config.container_wall_m, 1e-4f);
      const Eigen::Vector2f offset = (ball.centre() - outer.centre()).head<2>();
      if (holder != "mug") {
        EXPECT_LT(offset.norm(), 1e-3f) << "centred in its container";
      }
      EXPECT_LT(ball.size().x(), outer.size().x());
    }
  }
  EXPECT_GT(kinds["mug"] + kinds["pot"] + kinds["bowl"], 0);
  EXPECT_GT(kinds["ball"], 0);
  EXPECT_EQ(kinds["cylinder"], 0) << "every round object is a container";
  TabletopSceneConfig bad;
  bad.container_probability = -0.1f;
  EXPECT_FALSE(bad.Validate().ok());
  bad = {};
  bad.container_wall_m = 0.05f;
  EXPECT_FALSE(bad.Validate().ok());
}

// Pairs of objects standing on the table whose footprint circles (about their centres, through
// their corners) overlap: never for objects placed freely, which keep 1 cm between the circles.
int OverlappingFootprints(const TabletopScene& scene) {
  int pairs = 0;
  for (std::size_t a = 1; a < scene.placed.size(); ++a) {
    for (std::size_t b = a + 1; b < scene.placed.size(); ++b) {
      if (scene.resting_on[a] != 1 || scene.resting_on[b] != 1) continue;
      const MeshBounds ba = Bounds(*scene.placed[a].mesh), bb = Bounds(*scene.placed[b].mesh);
      const float ra = 0.5f * (ba.max - ba.min).head<2>().norm();
      const float rb = 0.5f * (bb.max - bb.min).head<2>().norm();
      const Eigen::Vector3f d = scene.placed[a].world_from_mesh.translation() -
                                scene.placed[b].world_from_mesh.translation();
      pairs += d.head<2>().norm() < ra + rb;
    }
  }
  return pairs;
}

TEST(TabletopSceneTest, TouchingObjectsStandAgainstABoxAndPaintColoursEachObject) {
  TabletopSceneConfig config;
  config.min_objects = 5;
  config.max_objects = 8;
  config.stack_probability = 0;  // a stacked object touches its box too
  TabletopSceneConfig touching = config;
  touching.touch_probability = 1;
  touching.paint = true;
  int apart = 0, touching_pairs = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    auto spaced = GenerateTabletopScene(config, seed);
    auto crowded = GenerateTabletopScene(touching, seed);
    ASSERT_TRUE(spaced.ok() && crowded.ok());
    EXPECT_TRUE(spaced->cloud.rgb.empty());
    apart += OverlappingFootprints(*spaced);
    touching_pairs += OverlappingFootprints(*crowded);
    // Every object's points share its colour up to the brightness noise; the table is grey.
    ASSERT_EQ(crowded->cloud.rgb.size(), crowded->cloud.size());
    std::vector<Eigen::Vector3f> first(crowded->placed.size() + 1, Eigen::Vector3f::Constant(-1));
    for (std::size_t i = 0; i < crowded->cloud.size(); ++i) {
      const std::uint32_t id = crowded->cloud.label[i], c = crowded->cloud.rgb[i];
      if (id == 0) continue;
      const Eigen::Vector3f rgb(static_cast<float>((c >> 16) & 0xff),
                                static_cast<float>((c >> 8) & 0xff), static_cast<float>(c & 0xff));
      if (id == 1) {
        EXPECT_NEAR(rgb.x(), rgb.z(), 1.0f);
      }
      const Eigen::Vector3f chroma = rgb / std::max(rgb.sum(), 1.0f);
      if (first[id].x() < 0) first[id] = chroma;
      EXPECT_LT((chroma - first[id]).norm(), 0.02f) << "object " << id;
    }
  }
  EXPECT_EQ(apart, 0) << "objects placed freely keep 1 cm apart";
  EXPECT_GE(touching_pairs, 4) << "objects set against a box side come closer than that";
  TabletopSceneConfig bad;
  bad.touch_probability = -0.1f;
  EXPECT_FALSE(bad.Validate().ok());
}

}  // namespace
}  // namespace affordance::core
