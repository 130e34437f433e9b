#pragma once
// Generated rooms of furniture for testing what the product is for: a floor and four walls, with
// cabinets of drawers, cupboards with doors, doors and windows in the walls (with handles and
// frames), beds, sofas, a table with chairs. Every piece is made of boxes (primitive_meshes.h).
// Each part belongs to an instance with an affordance label (the study's three, thesis Section
// 1.2): a drawer (its front and handle) is `grab_pull`, a door or window leaf (and its handle)
// is `grab_push`, a cabinet body, bed, sofa, table or chair is `rigid`. Door and window frames
// belong to the wall. The floor is instance 1 and the walls instance 2; the furniture follows.
// Rendered views carry the instance id per point (Cloud::label, 0 = no reading), like mOSD's
// ground truth. World frame: the floor is z = 0 on [0, size.x] x [0, size.y], +z up.
// Deterministic for a seed.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud.h"
#include "core/status.h"
#include "core/virtual_sensor/depth_sensor.h"
#include "core/virtual_sensor/rasterizer.h"
#include "core/virtual_sensor/triangle_mesh.h"
#include "core/virtual_sensor/view_sampling.h"

namespace affordance::core {

// Width (along the wall or the piece's front), depth (out of the wall), height, metres.
struct SizeRange {
  Eigen::Vector3f min, max;
};

enum class FurnitureKind {
  kFloor,
  kWall,
  kCabinet,
  kDrawer,
  kCupboard,
  kCupboardDoor,
  kDoor,
  kWindow,
  kBed,
  kSofa,
  kTable,
  kChair
};
const char* FurnitureKindName(FurnitureKind kind);
// rigid, grab_pull (drawers) or grab_push (doors, windows, cupboard doors), as the study assigns
// them (thesis Table 5.1); "floor" and "wall" for the room itself (never taught).
const char* FurnitureLabel(FurnitureKind kind);

struct FurnitureRoomConfig {
  Eigen::Vector2f room_min{3.5f, 3.0f}, room_max{5.5f, 4.5f};  // floor sides
  float wall_height_m = 2.5f;
  int min_wall_pieces = 3, max_wall_pieces = 6;  // along the walls, doors and windows included
  float table_probability = 0.7f;                // a table (with 1-3 chairs) in the middle
  // Plausible ranges (a typical room's furniture); pieces are drawn uniformly inside them.
  SizeRange cabinet{{0.5f, 0.40f, 0.6f}, {1.2f, 0.60f, 1.3f}};  // chest of drawers
  SizeRange cupboard{{0.5f, 0.45f, 0.8f}, {1.2f, 0.65f, 2.0f}};
  SizeRange door{{0.70f, 0.04f, 1.95f}, {0.95f, 0.05f, 2.10f}};
  SizeRange window{{0.6f, 0.05f, 0.8f}, {1.4f, 0.07f, 1.3f}};
  SizeRange bed{{0.9f, 1.9f, 0.8f}, {1.8f, 2.1f, 1.1f}};  // height: the headboard's
  SizeRange sofa{{1.4f, 0.80f, 0.75f}, {2.2f, 0.95f, 0.95f}};
  SizeRange table{{0.8f, 0.6f, 0.70f}, {1.6f, 0.9f, 0.78f}};
  SizeRange chair{{0.40f, 0.40f, 0.80f}, {0.50f, 0.50f, 0.95f}};
  float window_sill_min_m = 0.8f, window_sill_max_m = 1.0f;
  float drawer_height_min_m = 0.12f, drawer_height_max_m = 0.30f;

  Status Validate() const;
};

struct FurnitureInstance {
  FurnitureKind kind = FurnitureKind::kCabinet;
  std::string label;                                 // FurnitureLabel(kind)
  Eigen::Vector3f size = Eigen::Vector3f::Zero();    // drawn width, depth, height
  MeshBounds bounds;                                 // world axis-aligned box of its parts
  Eigen::Vector3f front = Eigen::Vector3f::UnitY();  // horizontal unit normal of its front
  bool free_standing = false;                        // seen from any side (table, chair)
};

struct FurnitureRoom {
  Eigen::Vector2f size = Eigen::Vector2f::Zero();
  std::vector<TriangleMesh> meshes;
  std::vector<PlacedMesh> placed;  // PlacedMesh::id = the instance id (index + 1)
  std::vector<FurnitureInstance> instances;
};

constexpr std::uint32_t kFloorInstance = 1, kWallInstance = 2;

// Pieces never overlap (their footprints are kept apart); every piece stands on the floor, wall
// pieces with their back against a wall, windows at sill height.
StatusOr<FurnitureRoom> GenerateFurnitureRoom(const FurnitureRoomConfig& config,
                                              std::uint64_t seed);

// `count` camera_from_world poses from which a standing robot sees instance `id`: from in front
// of it (within +-60 degrees of its front, any side for free-standing pieces), at a height and
// horizontal distance drawn from `range`, kept inside the room, aimed at its centre.
StatusOr<std::vector<Eigen::Isometry3f>> InstanceViews(const FurnitureRoom& room, std::uint32_t id,
                                                       int count, const ViewRange& range,
                                                       std::uint64_t seed);

// The room seen from `camera_from_world` by `sensor`: organized, Cloud::label = instance id.
StatusOr<Cloud> RenderRoomView(const FurnitureRoom& room,
                               const Eigen::Isometry3f& camera_from_world,
                               const DepthSensorConfig& sensor, std::uint64_t seed);

}  // namespace affordance::core
