// Generated furniture rooms: pieces in their size ranges and apart, labels by kind, a door's points
// inside its rectangle through both virtual sensors, the same seed giving the same room.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/virtual_sensor/furniture_room.h"
#include "core/virtual_sensor/primitive_meshes.h"

namespace affordance::core {
namespace {

bool InBox(const Eigen::Vector3f& p, const MeshBounds& b, float tolerance) {
  return (p.array() >= b.min.array() - tolerance).all() &&
         (p.array() <= b.max.array() + tolerance).all();
}

bool InRange(const Eigen::Vector3f& size, const SizeRange& r) {
  return (size.array() >= r.min.array() - 1e-5f).all() &&
         (size.array() <= r.max.array() + 1e-5f).all();
}

TEST(FurnitureRoomTest, PiecesHaveSizesInRangeLabelsByKindAndDoNotOverlap) {
  const FurnitureRoomConfig config;
  std::map<std::string, int> labels;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    auto room = GenerateFurnitureRoom(config, seed);
    ASSERT_TRUE(room.ok()) << room.status().ToString();
    ASSERT_GE(room->instances.size(), 5u);
    EXPECT_EQ(room->instances[kFloorInstance - 1].kind, FurnitureKind::kFloor);
    EXPECT_EQ(room->instances[kWallInstance - 1].kind, FurnitureKind::kWall);
    EXPECT_TRUE((room->size.array() >= config.room_min.array()).all() &&
                (room->size.array() <= config.room_max.array()).all());
    const MeshBounds inside{
        {-0.001f, -0.001f, -0.001f},
        {room->size.x() + 0.001f, room->size.y() + 0.001f, config.wall_height_m + 0.001f}};
    std::vector<const FurnitureInstance*> on_floor;
    for (const FurnitureInstance& instance : room->instances) {
      ++labels[instance.label];
      EXPECT_EQ(instance.label, FurnitureLabel(instance.kind));
      EXPECT_TRUE(InBox(instance.bounds.min, inside, 0) && InBox(instance.bounds.max, inside, 0))
          << FurnitureKindName(instance.kind);
      const std::map<FurnitureKind, const SizeRange*> ranges{
          {FurnitureKind::kCabinet, &config.cabinet}, {FurnitureKind::kCupboard, &config.cupboard},
          {FurnitureKind::kDoor, &config.door},       {FurnitureKind::kWindow, &config.window},
          {FurnitureKind::kBed, &config.bed},         {FurnitureKind::kSofa, &config.sofa},
          {FurnitureKind::kTable, &config.table},     {FurnitureKind::kChair, &config.chair}};
      const auto range = ranges.find(instance.kind);
      if (range != ranges.end()) {
        EXPECT_TRUE(InRange(instance.size, *range->second))
            << FurnitureKindName(instance.kind) << " " << instance.size.transpose();
        // The built piece is as tall as drawn (a bed's headboard, a chair's back).
        if (instance.kind != FurnitureKind::kWindow) {
          EXPECT_NEAR(instance.bounds.min.z(), 0.f, 1e-4f);
          EXPECT_NEAR(instance.bounds.max.z(), instance.size.z(), 1e-3f);
        }
      }
      if (instance.kind == FurnitureKind::kWindow) {
        EXPECT_GE(instance.bounds.min.z(), config.window_sill_min_m - 1e-4f);
        EXPECT_LE(instance.bounds.min.z(), config.window_sill_max_m + 1e-4f);
      }
      if (instance.kind == FurnitureKind::kDrawer) {
        EXPECT_GE(instance.size.z(), 0.5f * config.drawer_height_min_m);
        EXPECT_LE(instance.size.z(), 1.5f * config.drawer_height_max_m);
      }
      if (instance.kind == FurnitureKind::kCabinet || instance.kind == FurnitureKind::kCupboard ||
          instance.kind == FurnitureKind::kBed || instance.kind == FurnitureKind::kSofa ||
          instance.kind == FurnitureKind::kTable)
        on_floor.push_back(&instance);
    }
    // Footprints of floor-standing pieces are disjoint.
    for (std::size_t i = 0; i < on_floor.size(); ++i)
      for (std::size_t j = i + 1; j < on_floor.size(); ++j) {
        const MeshBounds& a = on_floor[i]->bounds;
        const MeshBounds& c = on_floor[j]->bounds;
        const bool apart = a.max.x() <= c.min.x() + 1e-4f || c.max.x() <= a.min.x() + 1e-4f ||
                           a.max.y() <= c.min.y() + 1e-4f || c.max.y() <= a.min.y() + 1e-4f;
        EXPECT_TRUE(apart) << FurnitureKindName(on_floor[i]->kind) << " and "
                           << FurnitureKindName(on_floor[j]->kind) << ", seed " << seed;
      }
  }
  EXPECT_GT(labels["grab_pull"], 6);
  EXPECT_GE(labels["grab_push"], 12);  // a door and a window in every room
  EXPECT_GT(labels["rigid"], 6);
}

TEST(FurnitureRoomTest, DoorViewsLabelTheDoorsPixelsInsideItsRectangleForBothSensors) {
  const FurnitureRoomConfig config;
  auto room = GenerateFurnitureRoom(config, 3);
  ASSERT_TRUE(room.ok()) << room.status().ToString();
  std::uint32_t door = 0;
  for (std::size_t i = 0; i < room->instances.size() && !door; ++i)
    if (room->instances[i].kind == FurnitureKind::kDoor) door = static_cast<std::uint32_t>(i + 1);
  ASSERT_NE(door, 0u);
  const MeshBounds& box = room->instances[door - 1].bounds;
  auto views = InstanceViews(*room, door, 3, ViewSamplingConfig{}.furniture, 11);
  ASSERT_TRUE(views.ok());
  for (const DepthSensorKind kind : {DepthSensorKind::kKinectV1, DepthSensorKind::kTimeOfFlight}) {
    DepthSensorConfig sensor;
    sensor.kind = kind;
    for (const Eigen::Isometry3f& pose : *views) {
      auto cloud = RenderRoomView(*room, pose, sensor, 5);
      ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
      ASSERT_EQ(cloud->label.size(), cloud->size());
      const Eigen::Isometry3f world_from_camera = pose.inverse();
      int door_points = 0, door_inside = 0, others_inside = 0, wall_points = 0;
      for (std::size_t i = 0; i < cloud->size(); ++i) {
        if (!cloud->points[i].allFinite()) {
          EXPECT_EQ(cloud->label[i], 0u);
          continue;
        }
        const Eigen::Vector3f p = world_from_camera * cloud->points[i];
        const bool inside = InBox(p, box, 0.0f);
        if (cloud->label[i] == door) {
          ++door_points;
          // Noise, edge blur and flying pixels move a few readings off the leaf.
          if (InBox(p, box, 0.03f)) ++door_inside;
        } else {
          if (cloud->label[i] == kWallInstance) ++wall_points;
          // The leaf is solid: what else reads inside its box is at its rim.
          if (inside && !InBox(p, {box.min.array() + 0.03f, box.max.array() - 0.03f}, 0)) continue;
          if (inside) ++others_inside;
        }
      }
      EXPECT_GT(door_points, 2000) << DepthSensorKindName(kind);
      EXPECT_GT(door_inside, 0.98 * door_points) << DepthSensorKindName(kind);
      EXPECT_LT(others_inside, 0.01 * door_points) << DepthSensorKindName(kind);
      EXPECT_GT(wall_points, 1000) << "the wall around the door is in view";
    }
  }
}

TEST(FurnitureRoomTest, DeterministicForASeedAndDifferentAcrossSeeds) {
  const FurnitureRoomConfig config;
  auto a = GenerateFurnitureRoom(config, 7), b = GenerateFurnitureRoom(config, 7),
       c = GenerateFurnitureRoom(config, 8);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  ASSERT_EQ(a->instances.size(), b->instances.size());
  for (std::size_t i = 0; i < a->instances.size(); ++i) {
    EXPECT_EQ(a->instances[i].kind, b->instances[i].kind);
    EXPECT_EQ(a->instances[i].bounds.min, b->instances[i].bounds.min);
    EXPECT_EQ(a->instances[i].bounds.max, b->instances[i].bounds.max);
  }
  EXPECT_NE(a->size, c->size);
  const auto views = InstanceViews(*a, 3, 1, ViewSamplingConfig{}.furniture, 2);
  ASSERT_TRUE(views.ok());
  DepthSensorConfig sensor;
  auto first = RenderRoomView(*a, views->front(), sensor, 9);
  auto second = RenderRoomView(*b, views->front(), sensor, 9);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->label, second->label);
  for (std::size_t i = 0; i < first->size(); ++i)
    if (first->points[i].allFinite()) {
      ASSERT_EQ(first->points[i], second->points[i]);
    }
}

TEST(FurnitureRoomTest, RejectsInvalidConfigurationsAndInstances) {
  FurnitureRoomConfig config;
  config.door.min.z() = 2.3f;
  EXPECT_EQ(GenerateFurnitureRoom(config, 1).status().code(), StatusCode::kInvalidArgument);
  config = {};
  config.wall_height_m = 2.0f;  // a 2.1 m door does not fit
  EXPECT_FALSE(config.Validate().ok());
  config = {};
  config.room_min.x() = 6;  // above room_max
  EXPECT_FALSE(config.Validate().ok());
  auto room = GenerateFurnitureRoom(FurnitureRoomConfig{}, 1);
  ASSERT_TRUE(room.ok());
  EXPECT_FALSE(InstanceViews(*room, 0, 1, ViewSamplingConfig{}.furniture, 1).ok());
  EXPECT_FALSE(InstanceViews(*room, static_cast<std::uint32_t>(room->instances.size() + 1), 1,
                             ViewSamplingConfig{}.furniture, 1)
                   .ok());
}

}  // namespace
}  // namespace affordance::core
