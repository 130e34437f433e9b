#include "core/virtual_sensor/furniture_room.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/virtual_sensor/primitive_meshes.h"

namespace affordance::core {
namespace {

constexpr float kTwoPi = 2 * static_cast<float>(M_PI);
constexpr float kTileM = 0.3f;  // floor and wall tiles: only tiles across the camera plane drop

// An axis-aligned floor rectangle kept clear of other pieces.
struct Footprint {
  Eigen::Vector2f min, max;
  bool Overlaps(const Footprint& o) const {
    return (min.array() < o.max.array()).all() && (o.min.array() < max.array()).all();
  }
};

class RoomBuilder {
 public:
  RoomBuilder(const FurnitureRoomConfig& config, std::uint64_t seed, FurnitureRoom* room)
      : config_(config), rng_(seed), room_(room) {}

  float Between(float lo, float hi) { return lo + (hi - lo) * unit_(rng_); }
  Eigen::Vector3f Draw(const SizeRange& r) {
    return {Between(r.min.x(), r.max.x()), Between(r.min.y(), r.max.y()),
            Between(r.min.z(), r.max.z())};
  }
  std::mt19937_64& rng() { return rng_; }

  std::uint32_t NewInstance(FurnitureKind kind, const Eigen::Vector3f& size,
                            const Eigen::Vector3f& front, bool free_standing = false) {
    FurnitureInstance instance;
    instance.kind = kind;
    instance.label = FurnitureLabel(kind);
    instance.size = size;
    instance.front = front;
    instance.free_standing = free_standing;
    room_->instances.push_back(instance);
    return static_cast<std::uint32_t>(room_->instances.size());
  }

  void Add(TriangleMesh mesh, const Eigen::Isometry3f& world_from_mesh, std::uint32_t id) {
    room_->meshes.push_back(std::move(mesh));
    room_->placed.push_back({nullptr, world_from_mesh, id});
  }

  // A box of `size` whose bottom face is centred at `at` in the piece's frame.
  void Box(const Eigen::Isometry3f& world_from_piece, const Eigen::Vector3f& at,
           const Eigen::Vector3f& size, std::uint32_t id) {
    Add(MakeBox(size), world_from_piece * Eigen::Translation3f(at), id);
  }

  // Pointers into `meshes` and each instance's world bounds, once every part is added.
  void Finish() {
    std::vector<bool> any(room_->instances.size(), false);
    for (std::size_t i = 0; i < room_->placed.size(); ++i) {
      PlacedMesh& placed = room_->placed[i];
      placed.mesh = &room_->meshes[i];
      MeshBounds& b = room_->instances[placed.id - 1].bounds;
      for (const Eigen::Vector3f& v : placed.mesh->vertices) {
        const Eigen::Vector3f w = placed.world_from_mesh * v;
        if (!any[placed.id - 1]) b.min = b.max = w;
        b.min = b.min.cwiseMin(w);
        b.max = b.max.cwiseMax(w);
        any[placed.id - 1] = true;
      }
    }
  }

 private:
  const FurnitureRoomConfig& config_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<float> unit_{0.f, 1.f};
  FurnitureRoom* room_;
};

// Wall k of the room: its start corner, the unit direction along it and its inward normal.
struct Wall {
  Eigen::Vector3f corner, along, inward;
  float length;
};

Wall WallOf(const Eigen::Vector2f& room, int k) {
  const float w = room.x(), d = room.y();
  switch (k) {
    case 0:
      return {{0, 0, 0}, Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(), w};
    case 1:
      return {{w, 0, 0}, Eigen::Vector3f::UnitY(), -Eigen::Vector3f::UnitX(), d};
    case 2:
      return {{w, d, 0}, -Eigen::Vector3f::UnitX(), -Eigen::Vector3f::UnitY(), w};
    default:
      return {{0, d, 0}, -Eigen::Vector3f::UnitY(), Eigen::Vector3f::UnitX(), d};
  }
}

// The frame of a piece standing against `wall` at `s` along it: x along the wall, y into the
// room, z up, origin on the wall at the floor.
Eigen::Isometry3f PieceFrame(const Wall& wall, float s) {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() << wall.along, wall.inward, Eigen::Vector3f::UnitZ();
  pose.translation() = wall.corner + s * wall.along;
  return pose;
}

// World footprint of the piece-frame rectangle [-w/2, w/2] x [0, depth].
Footprint WallFootprint(const Wall& wall, float s, float w, float depth) {
  const Eigen::Isometry3f pose = PieceFrame(wall, s);
  const Eigen::Vector3f a = pose * Eigen::Vector3f(-w / 2, 0, 0);
  const Eigen::Vector3f b = pose * Eigen::Vector3f(w / 2, depth, 0);
  return {a.head<2>().cwiseMin(b.head<2>()), a.head<2>().cwiseMax(b.head<2>())};
}

int TileLevels(float side) {
  return std::max(0, static_cast<int>(std::ceil(std::log2(std::max(side, kTileM) / kTileM))));
}

void BuildRoomShell(RoomBuilder& b, const FurnitureRoomConfig& config,
                    const Eigen::Vector2f& size) {
  const std::uint32_t floor =
      b.NewInstance(FurnitureKind::kFloor, {size.x(), size.y(), 0}, Eigen::Vector3f::UnitZ());
  const std::uint32_t wall = b.NewInstance(
      FurnitureKind::kWall, {size.x(), size.y(), config.wall_height_m}, Eigen::Vector3f::UnitZ());
  Eigen::Isometry3f floor_pose = Eigen::Isometry3f::Identity();
  floor_pose.translation() << size.x() / 2, size.y() / 2, 0;
  b.Add(Subdivide(MakeRectangle(size.x(), size.y()), TileLevels(size.maxCoeff())), floor_pose,
        floor);
  for (int k = 0; k < 4; ++k) {
    const Wall w = WallOf(size, k);
    // The rectangle's plane z = 0 stood up: its x along the wall, its y up.
    Eigen::Isometry3f pose = PieceFrame(w, w.length / 2);
    pose.translate(Eigen::Vector3f(0, 0, config.wall_height_m / 2));
    pose.rotate(Eigen::AngleAxisf(static_cast<float>(M_PI) / 2, Eigen::Vector3f::UnitX()));
    b.Add(Subdivide(MakeRectangle(w.length, config.wall_height_m),
                    TileLevels(std::max(w.length, config.wall_height_m))),
          pose, wall);
  }
}

// Piece builders: `f` is the piece frame (PieceFrame), `size` the drawn width, depth, height.
void BuildCabinet(RoomBuilder& b, const FurnitureRoomConfig& c, const Eigen::Isometry3f& f,
                  const Eigen::Vector3f& front, const Eigen::Vector3f& size) {
  const float w = size.x(), d = size.y(), h = size.z();
  b.Box(f, {0, d / 2, 0}, size, b.NewInstance(FurnitureKind::kCabinet, size, front));
  const float plinth = 0.06f, top = 0.02f, available = h - plinth - top;
  const int rows = std::clamp(
      static_cast<int>(
          std::lround(available / b.Between(c.drawer_height_min_m, c.drawer_height_max_m))),
      1, 6);
  const float row = available / rows;
  for (int r = 0; r < rows; ++r) {
    const Eigen::Vector3f front_size(w - 0.03f, 0.02f, row - 0.006f);
    const std::uint32_t id = b.NewInstance(FurnitureKind::kDrawer, front_size, front);
    const float z = plinth + r * row + 0.003f;
    b.Box(f, {0, d + 0.01f, z}, front_size, id);
    const float handle = std::min(0.35f * w, b.Between(0.10f, 0.20f));
    b.Box(f, {0, d + 0.0325f, z + front_size.z() / 2 - 0.01f}, {handle, 0.025f, 0.02f}, id);
  }
}

void BuildCupboard(RoomBuilder& b, const Eigen::Isometry3f& f, const Eigen::Vector3f& front,
                   const Eigen::Vector3f& size) {
  const float w = size.x(), d = size.y(), h = size.z();
  b.Box(f, {0, d / 2, 0}, size, b.NewInstance(FurnitureKind::kCupboard, size, front));
  const int leaves = w < 0.7f ? 1 : 2;
  const float leaf = w / leaves;
  for (int l = 0; l < leaves; ++l) {
    const Eigen::Vector3f leaf_size(leaf - 0.006f, 0.02f, h - 0.08f);
    const std::uint32_t id = b.NewInstance(FurnitureKind::kCupboardDoor, leaf_size, front);
    const float x = -w / 2 + (l + 0.5f) * leaf;
    b.Box(f, {x, d + 0.01f, 0.06f}, leaf_size, id);
    // A vertical bar by the free edge (towards the middle for a pair).
    const float edge =
        leaves == 1 ? leaf / 2 - 0.05f : (l == 0 ? leaf / 2 - 0.05f : -leaf / 2 + 0.05f);
    b.Box(f, {x + edge, d + 0.0325f, 0.06f + leaf_size.z() / 2 - 0.1f}, {0.02f, 0.025f, 0.2f}, id);
  }
}

void BuildDoor(RoomBuilder& b, const Eigen::Isometry3f& f, const Eigen::Vector3f& front,
               const Eigen::Vector3f& size) {
  const float w = size.x(), t = size.y(), h = size.z();
  const std::uint32_t id = b.NewInstance(FurnitureKind::kDoor, size, front);
  b.Box(f, {0, t / 2, 0}, size, id);
  // Lever handle: a stem out of the leaf and a bar pointing to the leaf's middle.
  const float x = w / 2 - 0.08f;
  b.Box(f, {x, t + 0.015f, 0.99f}, {0.03f, 0.03f, 0.03f}, id);
  b.Box(f, {x - 0.05f, t + 0.04f, 0.995f}, {0.13f, 0.02f, 0.02f}, id);
  // The frame belongs to the wall.
  const float jamb = 0.07f, depth = t + 0.02f;
  for (const float side : {-1.f, 1.f})
    b.Box(f, {side * (w / 2 + jamb / 2), depth / 2, 0}, {jamb, depth, h + jamb}, kWallInstance);
  b.Box(f, {0, depth / 2, h}, {w + 2 * jamb, depth, jamb}, kWallInstance);
}

void BuildWindow(RoomBuilder& b, const Eigen::Isometry3f& f, const Eigen::Vector3f& front,
                 const Eigen::Vector3f& size, float sill) {
  const float w = size.x(), t = size.y(), h = size.z();
  const std::uint32_t id = b.NewInstance(FurnitureKind::kWindow, size, front);
  b.Box(f, {0, t / 2, sill}, size, id);
  b.Box(f, {w / 2 - 0.05f, t + 0.015f, sill + h / 2 - 0.06f}, {0.025f, 0.03f, 0.12f}, id);
  const float bar = 0.06f, depth = t + 0.02f;
  for (const float side : {-1.f, 1.f})
    b.Box(f, {side * (w / 2 + bar / 2), depth / 2, sill - bar}, {bar, depth, h + 2 * bar},
          kWallInstance);
  b.Box(f, {0, depth / 2, sill + h}, {w + 2 * bar, depth, bar}, kWallInstance);
  b.Box(f, {0, 0.1f, sill - bar - 0.03f}, {w + 0.2f, 0.2f, 0.03f}, kWallInstance);  // the sill
}

void BuildBed(RoomBuilder& b, const Eigen::Isometry3f& f, const Eigen::Vector3f& front,
              const Eigen::Vector3f& size) {
  const float w = size.x(), l = size.y(), head = size.z();
  const std::uint32_t id = b.NewInstance(FurnitureKind::kBed, size, front);
  b.Box(f, {0, l / 2, 0}, {w, l, 0.3f}, id);
  b.Box(f, {0, l / 2 + 0.05f, 0.3f}, {w - 0.04f, l - 0.12f, 0.2f}, id);
  b.Box(f, {0, 0.025f, 0}, {w, 0.05f, head}, id);
}

void BuildSofa(RoomBuilder& b, const Eigen::Isometry3f& f, const Eigen::Vector3f& front,
               const Eigen::Vector3f& size) {
  const float w = size.x(), d = size.y(), h = size.z();
  const std::uint32_t id = b.NewInstance(FurnitureKind::kSofa, size, front);
  b.Box(f, {0, d / 2, 0}, {w - 0.36f, d, 0.42f}, id);
  b.Box(f, {0, 0.1f, 0}, {w - 0.36f, 0.2f, h}, id);
  for (const float side : {-1.f, 1.f})
    b.Box(f, {side * (w / 2 - 0.09f), d / 2, 0}, {0.18f, d, 0.62f}, id);
}

// Free-standing pieces: `f` centred on the piece, its front along +y.
void BuildTable(RoomBuilder& b, const Eigen::Isometry3f& f, const Eigen::Vector3f& size) {
  const float w = size.x(), d = size.y(), h = size.z();
  const std::uint32_t id =
      b.NewInstance(FurnitureKind::kTable, size, f.linear() * Eigen::Vector3f::UnitY(), true);
  b.Box(f, {0, 0, h - 0.03f}, {w, d, 0.03f}, id);
  for (const float sx : {-1.f, 1.f})
    for (const float sy : {-1.f, 1.f})
      b.Box(f, {sx * (w / 2 - 0.05f), sy * (d / 2 - 0.05f), 0}, {0.05f, 0.05f, h - 0.03f}, id);
}

void BuildChair(RoomBuilder& b, const Eigen::Isometry3f& f, const Eigen::Vector3f& size) {
  const float w = size.x(), d = size.y(), h = size.z();
  const std::uint32_t id =
      b.NewInstance(FurnitureKind::kChair, size, f.linear() * Eigen::Vector3f::UnitY(), true);
  const float seat = 0.45f;
  b.Box(f, {0, 0, seat - 0.04f}, {w, d, 0.04f}, id);
  for (const float sx : {-1.f, 1.f})
    for (const float sy : {-1.f, 1.f})
      b.Box(f, {sx * (w / 2 - 0.02f), sy * (d / 2 - 0.02f), 0}, {0.035f, 0.035f, seat - 0.04f}, id);
  b.Box(f, {0, -d / 2 + 0.02f, seat}, {w, 0.04f, h - seat}, id);
}

Status CheckRange(const SizeRange& r, const char* name) {
  if (!((r.min.array() > 0).all() && (r.min.array() <= r.max.array()).all() &&
        (r.max.array() <= 3).all()))
    return InvalidArgument(std::string("furniture room: ") + name +
                           " sizes need 0 < min <= max <= 3 m");
  return Status::Ok();
}

}  // namespace

const char* FurnitureKindName(FurnitureKind kind) {
  switch (kind) {
    case FurnitureKind::kFloor:
      return "floor";
    case FurnitureKind::kWall:
      return "wall";
    case FurnitureKind::kCabinet:
      return "cabinet";
    case FurnitureKind::kDrawer:
      return "drawer";
    case FurnitureKind::kCupboard:
      return "cupboard";
    case FurnitureKind::kCupboardDoor:
      return "cupboard_door";
    case FurnitureKind::kDoor:
      return "door";
    case FurnitureKind::kWindow:
      return "window";
    case FurnitureKind::kBed:
      return "bed";
    case FurnitureKind::kSofa:
      return "sofa";
    case FurnitureKind::kTable:
      return "table";
    case FurnitureKind::kChair:
      return "chair";
  }
  return "?";
}

const char* FurnitureLabel(FurnitureKind kind) {
  switch (kind) {
    case FurnitureKind::kFloor:
      return "floor";
    case FurnitureKind::kWall:
      return "wall";
    case FurnitureKind::kDrawer:
      return "grab_pull";
    case FurnitureKind::kCupboardDoor:
    case FurnitureKind::kDoor:
    case FurnitureKind::kWindow:
      return "grab_push";
    default:
      return "rigid";
  }
}

Status FurnitureRoomConfig::Validate() const {
  if (!((room_min.array() >= 2).all() && (room_min.array() <= room_max.array()).all() &&
        (room_max.array() <= 12).all()))
    return InvalidArgument("furniture room: need 2 <= room_min <= room_max <= 12 m");
  if (min_wall_pieces < 0 || min_wall_pieces > max_wall_pieces || max_wall_pieces > 30)
    return InvalidArgument("furniture room: need 0 <= min_wall_pieces <= max_wall_pieces <= 30");
  if (!(table_probability >= 0 && table_probability <= 1))
    return InvalidArgument("furniture room: table_probability must be in [0, 1]");
  for (const auto& [range, name] : {std::pair{&cabinet, "cabinet"},
                                    {&cupboard, "cupboard"},
                                    {&door, "door"},
                                    {&window, "window"},
                                    {&bed, "bed"},
                                    {&sofa, "sofa"},
                                    {&table, "table"},
                                    {&chair, "chair"}})
    AFF_RETURN_IF_ERROR(CheckRange(*range, name));
  if (!(window_sill_min_m > 0 && window_sill_min_m <= window_sill_max_m))
    return InvalidArgument("furniture room: need 0 < window_sill_min_m <= window_sill_max_m");
  if (!(drawer_height_min_m >= 0.05f && drawer_height_min_m <= drawer_height_max_m))
    return InvalidArgument("furniture room: need 0.05 <= drawer_height_min_m <= max");
  if (chair.max.z() <= 0.5f)
    return InvalidArgument("furniture room: a chair's back must reach above its 0.45 m seat");
  const float tallest = std::max({door.max.z() + 0.07f, window_sill_max_m + window.max.z() + 0.06f,
                                  cupboard.max.z(), cabinet.max.z()});
  if (!(wall_height_m > tallest && wall_height_m <= 5))
    return InvalidArgument("furniture room: wall_height_m must exceed the tallest piece, <= 5 m");
  return Status::Ok();
}

StatusOr<FurnitureRoom> GenerateFurnitureRoom(const FurnitureRoomConfig& config,
                                              std::uint64_t seed) {
  AFF_RETURN_IF_ERROR(config.Validate());
  FurnitureRoom room;
  RoomBuilder b(config, seed, &room);
  room.size = {b.Between(config.room_min.x(), config.room_max.x()),
               b.Between(config.room_min.y(), config.room_max.y())};
  BuildRoomShell(b, config, room.size);

  std::vector<Footprint> taken;                       // on the floor
  std::vector<std::vector<Eigen::Vector2f>> used(4);  // per wall: occupied [from, to]
  const int pieces = config.min_wall_pieces +
                     static_cast<int>(b.Between(0, 0.9999f) *
                                      (config.max_wall_pieces - config.min_wall_pieces + 1));
  // The first three are a door, a chest of drawers and a window; the rest drawn at random.
  const FurnitureKind order[] = {FurnitureKind::kDoor, FurnitureKind::kCabinet,
                                 FurnitureKind::kWindow};
  const FurnitureKind random_kinds[] = {FurnitureKind::kCabinet, FurnitureKind::kCupboard,
                                        FurnitureKind::kWindow,  FurnitureKind::kBed,
                                        FurnitureKind::kSofa,    FurnitureKind::kDoor};
  const float gap = 0.05f;
  for (int p = 0; p < pieces; ++p) {
    const FurnitureKind kind =
        p < 3 ? order[p] : random_kinds[static_cast<int>(b.Between(0, 5.9999f))];
    const SizeRange& range = kind == FurnitureKind::kDoor       ? config.door
                             : kind == FurnitureKind::kCabinet  ? config.cabinet
                             : kind == FurnitureKind::kCupboard ? config.cupboard
                             : kind == FurnitureKind::kWindow   ? config.window
                             : kind == FurnitureKind::kBed      ? config.bed
                                                                : config.sofa;
    const Eigen::Vector3f size = b.Draw(range);
    // Floor kept clear in front: a door's swing, the piece's own depth otherwise.
    const float clear = kind == FurnitureKind::kDoor     ? 0.8f
                        : kind == FurnitureKind::kWindow ? 0.f
                                                         : size.y() + 0.05f;
    for (int attempt = 0; attempt < 40; ++attempt) {
      const int k = static_cast<int>(b.Between(0, 3.9999f));
      const Wall wall = WallOf(room.size, k);
      const float half = size.x() / 2 + (kind == FurnitureKind::kDoor ? 0.07f : 0.06f);
      if (wall.length < 2 * half + 2 * gap) continue;
      const float s = b.Between(half + gap, wall.length - half - gap);
      bool free = true;
      for (const Eigen::Vector2f& span : used[k])
        free = free && (s + half + gap <= span.x() || s - half - gap >= span.y());
      const Footprint footprint = WallFootprint(wall, s, 2 * half, std::max(clear, 0.01f));
      if (clear > 0)
        for (const Footprint& t : taken) free = free && !footprint.Overlaps(t);
      if (!free) continue;
      used[k].emplace_back(s - half, s + half);
      if (clear > 0) taken.push_back(footprint);
      const Eigen::Isometry3f f = PieceFrame(wall, s);
      switch (kind) {
        case FurnitureKind::kDoor:
          BuildDoor(b, f, wall.inward, size);
          break;
        case FurnitureKind::kCabinet:
          BuildCabinet(b, config, f, wall.inward, size);
          break;
        case FurnitureKind::kCupboard:
          BuildCupboard(b, f, wall.inward, size);
          break;
        case FurnitureKind::kWindow:
          BuildWindow(b, f, wall.inward, size,
                      b.Between(config.window_sill_min_m, config.window_sill_max_m));
          break;
        case FurnitureKind::kBed:
          BuildBed(b, f, wall.inward, size);
          break;
        default:
          BuildSofa(b, f, wall.inward, size);
          break;
      }
      break;
    }
  }

  // A table with chairs in the free middle of the room.
  if (b.Between(0, 1) < config.table_probability) {
    const Eigen::Vector3f size = b.Draw(config.table);
    const bool turned = b.Between(0, 1) < 0.5f;
    const float reach = 0.6f;  // chairs around it
    const Eigen::Vector2f half =
        (turned ? Eigen::Vector2f(size.y(), size.x()) : size.head<2>()) / 2 +
        Eigen::Vector2f::Constant(reach);
    for (int attempt = 0; attempt < 40; ++attempt) {
      if ((room.size.array() < 2 * half.array() + 0.1f).any()) break;
      const Eigen::Vector2f c(b.Between(half.x() + 0.05f, room.size.x() - half.x() - 0.05f),
                              b.Between(half.y() + 0.05f, room.size.y() - half.y() - 0.05f));
      const Footprint footprint{c - half, c + half};
      bool free = true;
      for (const Footprint& t : taken) free = free && !footprint.Overlaps(t);
      if (!free) continue;
      taken.push_back(footprint);
      Eigen::Isometry3f f = Eigen::Isometry3f::Identity();
      f.translation() << c.x(), c.y(), 0;
      if (turned)
        f.rotate(Eigen::AngleAxisf(static_cast<float>(M_PI) / 2, Eigen::Vector3f::UnitZ()));
      BuildTable(b, f, size);
      // 1 to 3 chairs at the table's sides, facing it.
      const int chairs = 1 + static_cast<int>(b.Between(0, 2.9999f));
      const float side_offset[4][2] = {{0, -1}, {0, 1}, {-1, 0}, {1, 0}};
      for (int i = 0; i < chairs; ++i) {
        const Eigen::Vector3f chair = b.Draw(config.chair);
        const float* o = side_offset[i];
        const Eigen::Vector3f at(o[0] * (size.x() / 2 + 0.25f), o[1] * (size.y() / 2 + 0.25f), 0);
        Eigen::Isometry3f cf = f * Eigen::Translation3f(at);
        // The chair's front (+y) towards the table.
        cf.rotate(Eigen::AngleAxisf(std::atan2(-o[1], -o[0]) - static_cast<float>(M_PI) / 2,
                                    Eigen::Vector3f::UnitZ()));
        BuildChair(b, cf, chair);
      }
      break;
    }
  }
  b.Finish();
  return room;
}

StatusOr<std::vector<Eigen::Isometry3f>> InstanceViews(const FurnitureRoom& room, std::uint32_t id,
                                                       int count, const ViewRange& range,
                                                       std::uint64_t seed) {
  if (id == 0 || id > room.instances.size())
    return InvalidArgument("furniture views: no instance " + std::to_string(id));
  if (count < 1 || count > 1000) return InvalidArgument("furniture views: count must be 1..1000");
  ViewSamplingConfig check;
  check.furniture = range;
  AFF_RETURN_IF_ERROR(check.Validate());
  const FurnitureInstance& instance = room.instances[id - 1];
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  auto between = [&](float lo, float hi) { return lo + (hi - lo) * unit(rng); };
  const Eigen::Vector3f centre = instance.bounds.centre();
  const float facing = std::atan2(instance.front.y(), instance.front.x());
  const float spread = static_cast<float>(M_PI) / 3;
  std::vector<Eigen::Isometry3f> views;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3f eye;
    // The robot stands in the room, clear of the pieces it could not stand in.
    for (int attempt = 0; attempt < 30; ++attempt) {
      const float azimuth =
          instance.free_standing ? between(0, kTwoPi) : facing + spread * (2 * unit(rng) - 1);
      const float distance = between(range.distance_min_m, range.distance_max_m);
      eye << centre.x() + distance * std::cos(azimuth), centre.y() + distance * std::sin(azimuth),
          between(range.height_min_m, range.height_max_m);
      eye.x() = std::clamp(eye.x(), 0.25f, room.size.x() - 0.25f);
      eye.y() = std::clamp(eye.y(), 0.25f, room.size.y() - 0.25f);
      bool clear = true;
      for (std::size_t j = kWallInstance; j < room.instances.size() && clear; ++j) {
        const MeshBounds& b = room.instances[j].bounds;
        clear = b.min.z() > 0.5f || (eye.x() < b.min.x() - 0.2f || eye.x() > b.max.x() + 0.2f ||
                                     eye.y() < b.min.y() - 0.2f || eye.y() > b.max.y() + 0.2f);
      }
      if (clear) break;
    }
    views.push_back(LookAt(eye, centre));
  }
  return views;
}

StatusOr<Cloud> RenderRoomView(const FurnitureRoom& room,
                               const Eigen::Isometry3f& camera_from_world,
                               const DepthSensorConfig& sensor, std::uint64_t seed) {
  return SimulateSensorCloud(room.placed, camera_from_world, sensor, seed);
}

}  // namespace affordance::core
