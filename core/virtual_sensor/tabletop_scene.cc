#include "core/virtual_sensor/tabletop_scene.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/virtual_sensor/primitive_meshes.h"

namespace affordance::core {

Status TabletopSceneConfig::Validate() const {
  if (min_objects < 0 || min_objects > max_objects || max_objects > 50)
    return InvalidArgument("tabletop scene: need 0 <= min_objects <= max_objects <= 50");
  if (!(table_size.x() > 0.2f && table_size.y() > 0.2f && table_size.maxCoeff() <= 5))
    return InvalidArgument("tabletop scene: table sides must be in (0.2, 5] m");
  auto range = [](float lo, float hi) { return lo > 0 && lo <= hi && hi <= 2; };
  if (!range(box_side_min_m, box_side_max_m) || !range(box_height_min_m, box_height_max_m) ||
      !range(cylinder_diameter_min_m, cylinder_diameter_max_m) ||
      !range(cylinder_height_min_m, cylinder_height_max_m))
    return InvalidArgument("tabletop scene: object sizes need 0 < min <= max <= 2 m");
  const auto probability = [](float p) { return p >= 0 && p <= 1; };
  if (!probability(stack_probability) || !probability(touch_probability) ||
      !probability(flat_box_probability) || !probability(lying_probability) ||
      !probability(container_probability) || !probability(contents_probability))
    return InvalidArgument(
        "tabletop scene: stack, touch, flat-box, lying, container and contents probabilities must "
        "be in [0, 1]");
  if (!(container_wall_m > 0 && 4 * container_wall_m < cylinder_diameter_min_m))
    return InvalidArgument(
        "tabletop scene: container_wall_m must be in (0, cylinder_diameter_min_m / 4)");
  if (!range(flat_height_min_m, flat_height_max_m))
    return InvalidArgument("tabletop scene: flat box heights need 0 < min <= max <= 2 m");
  if (!(touch_gap_m >= 0 && touch_gap_m < 0.1f) || !(touch_turn_deg >= 0 && touch_turn_deg <= 90) ||
      !(paint_noise >= 0 && paint_noise < 1) ||
      !(paint_grey_probability >= 0 && paint_grey_probability <= 1))
    return InvalidArgument(
        "tabletop scene: touch_gap_m in [0, 0.1), paint_noise in [0, 1), paint_grey_probability in "
        "[0, 1]");
  ViewSamplingConfig views;
  views.tabletop = view;
  AFF_RETURN_IF_ERROR(views.Validate());
  return sensor.Validate();
}

StatusOr<TabletopScene> GenerateTabletopScene(const TabletopSceneConfig& config,
                                              std::uint64_t seed) {
  AFF_RETURN_IF_ERROR(config.Validate());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  auto between = [&](float lo, float hi) { return lo + (hi - lo) * unit(rng); };
  TabletopScene scene;
  const int count =
      config.min_objects +
      static_cast<int>(unit(rng) * (config.max_objects - config.min_objects + 1) * 0.9999f);
  scene.meshes.reserve(count + 1);  // PlacedMesh points into it
  const float thickness = 0.03f;
  scene.meshes.push_back(MakeBox({config.table_size.x(), config.table_size.y(), thickness}));
  Eigen::Isometry3f table_pose = Eigen::Isometry3f::Identity();
  table_pose.translation().z() = -thickness;
  scene.placed.push_back({nullptr, table_pose, 1});
  scene.labels.push_back("table");
  scene.resting_on.push_back(0);

  struct Footprint {
    Eigen::Vector2f centre;
    float radius;
    float top;             // height of its top face
    bool flat_top;         // a box
    Eigen::Vector2f half;  // box half sides (axis-aligned in its own frame)
    float yaw;
  };
  std::vector<Footprint> on_table;
  for (int i = 0; i < count; ++i) {
    const bool box = unit(rng) < 0.5f;
    TriangleMesh mesh;
    Eigen::Vector2f half;
    float height;
    std::string label = box ? "box" : "cylinder";
    float inner_diameter = 0, floor = 0;  // of a container: what a ball inside may fill
    if (box) {
      half = {between(config.box_side_min_m, config.box_side_max_m) / 2,
              between(config.box_side_min_m, config.box_side_max_m) / 2};
      const bool flat = config.flat_box_probability > 0 && unit(rng) < config.flat_box_probability;
      height = flat ? between(config.flat_height_min_m, config.flat_height_max_m)
                    : between(config.box_height_min_m, config.box_height_max_m);
      mesh = MakeBox({2 * half.x(), 2 * half.y(), height});
    } else {
      const float d = between(config.cylinder_diameter_min_m, config.cylinder_diameter_max_m);
      half = {d / 2, d / 2};
      height = between(config.cylinder_height_min_m, config.cylinder_height_max_m);
      const bool container =
          config.container_probability > 0 && unit(rng) < config.container_probability;
      const float wall = config.container_wall_m;
      if (!container) {
        mesh = MakeCylinder(d, height);
      } else if (const float kind = unit(rng); kind < 1.f / 3) {
        const float reach = 0.3f * d;
        mesh = MakeMug(d, height, wall, reach);
        const float handle_yaw = between(0, 2 * static_cast<float>(M_PI));
        for (Eigen::Vector3f& v : mesh.vertices)
          v = Eigen::AngleAxisf(handle_yaw, Eigen::Vector3f::UnitZ()) * v;
        half = Eigen::Vector2f::Constant(d / 2 + reach);
        label = "mug";
      } else if (kind < 2.f / 3) {
        mesh = MakePot(d, height, wall);
        label = "pot";
      } else {
        const float diameter = 1.6f * d;
        height = between(0.35f, 0.5f) * diameter;
        mesh = MakeBowl(diameter, height, wall);
        half = {diameter / 2, diameter / 2};
        label = "bowl";
      }
      if (container) {
        inner_diameter = 2 * (half.x() - wall);
        if (label == "mug") inner_diameter = d - 2 * wall;
        floor = wall;
      }
    }
    float yaw = between(0, 2 * static_cast<float>(M_PI));
    Eigen::Vector3f position;
    int support = 1;
    // Stack on an earlier box whose top is larger than this object's footprint; a lying cylinder
    // (length `height`, along the box's longer side) needs only its diameter to fit, and its ends
    // must clear the other objects on the table.
    bool stacked = false, lying = false;
    Eigen::Vector2f axis = Eigen::Vector2f::UnitX();
    if (unit(rng) < config.stack_probability) {
      lying = label == "cylinder" && config.lying_probability > 0 &&
              unit(rng) < config.lying_probability;
      for (std::size_t s = 0; s < on_table.size() && !stacked; ++s) {
        Footprint& below = on_table[s];
        if (!below.flat_top || below.half.minCoeff() < (lying ? half.x() : half.norm())) continue;
        if (lying) {
          const Eigen::Rotation2Df turn(below.yaw);
          axis = turn * (below.half.x() >= below.half.y() ? Eigen::Vector2f::UnitX()
                                                          : Eigen::Vector2f::UnitY());
          bool clear = true;
          for (std::size_t o = 0; o < on_table.size() && clear; ++o) {
            if (o == s || on_table[o].radius == 0) continue;
            const Eigen::Vector2f d = on_table[o].centre - below.centre;
            const float along = std::clamp(d.dot(axis), -height / 2, height / 2);
            clear = (d - along * axis).norm() > on_table[o].radius + half.x() + 0.01f;
          }
          if (!clear) continue;
        }
        position = {below.centre.x(), below.centre.y(), below.top};
        support = static_cast<int>(s) + 2;
        stacked = true;
        below.flat_top = false;  // one object per box top: two would stand inside each other
      }
    }
    lying = lying && stacked;
    bool touching = false;
    if (!stacked && config.touch_probability > 0 && unit(rng) < config.touch_probability) {
      for (std::size_t s = 0; s < on_table.size() && !touching; ++s) {
        const Footprint& next_to = on_table[s];
        if (!next_to.flat_top) continue;
        // Against the side facing local +x or -x, slid along it within half its length, turned
        // by up to touch_turn_deg: its extreme along that side's normal just clears the side.
        const float side = unit(rng) < 0.5f ? -1.f : 1.f;
        const float turn_by =
            between(-1, 1) * config.touch_turn_deg * static_cast<float>(M_PI) / 180.0f;
        const float reach =
            half.x() * std::abs(std::cos(turn_by)) + half.y() * std::abs(std::sin(turn_by));
        const Eigen::Rotation2Df turn(next_to.yaw);
        const Eigen::Vector2f offset(side * (next_to.half.x() + reach + config.touch_gap_m),
                                     between(-next_to.half.y(), next_to.half.y()) * 0.5f);
        const Eigen::Vector2f c = next_to.centre + turn * offset;
        const float radius = half.norm();
        bool fits = std::abs(c.x()) <= config.table_size.x() / 2 - radius &&
                    std::abs(c.y()) <= config.table_size.y() / 2 - radius;
        for (std::size_t o = 0; o < on_table.size() && fits; ++o) {
          if (o != s) fits = (on_table[o].centre - c).norm() > on_table[o].radius + radius + 0.01f;
        }
        if (!fits) continue;
        position = {c.x(), c.y(), 0.f};
        yaw = next_to.yaw + turn_by;
        touching = true;
      }
    }
    if (!stacked && !touching) {
      const float radius = half.norm();
      bool placed = false;
      for (int attempt = 0; attempt < 50 && !placed; ++attempt) {
        const Eigen::Vector2f c(
            between(-config.table_size.x() / 2 + radius, config.table_size.x() / 2 - radius),
            between(-config.table_size.y() / 2 + radius, config.table_size.y() / 2 - radius));
        placed = true;
        for (const Footprint& f : on_table)
          placed = placed && (f.centre - c).norm() > f.radius + radius + 0.01f;
        if (placed) position = {c.x(), c.y(), 0.f};
      }
      if (!placed) continue;  // the table is full
    }
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.translation() = position;
    if (lying) {  // the axis (the mesh's z, 0..height) laid along `axis`, resting on the box top
      pose.translate(Eigen::Vector3f(0, 0, half.x()));
      pose.rotate(Eigen::AngleAxisf(std::atan2(axis.y(), axis.x()), Eigen::Vector3f::UnitZ()));
      pose.rotate(Eigen::AngleAxisf(static_cast<float>(M_PI) / 2, Eigen::Vector3f::UnitY()));
      pose.translate(Eigen::Vector3f(0, 0, -height / 2));
    } else {
      pose.rotate(Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()));
    }
    scene.meshes.push_back(std::move(mesh));
    const std::uint32_t id = static_cast<std::uint32_t>(scene.placed.size() + 1);
    scene.placed.push_back({nullptr, pose, id});
    scene.labels.push_back(label);
    scene.resting_on.push_back(support);
    // Only objects standing on the table take part in stacking and spacing (one level).
    on_table.push_back(
        {position.head<2>(), half.norm(), position.z() + height, box && !stacked, half, yaw});
    if (stacked) on_table.back().radius = lying ? height / 2 : 0;  // a lying one's ends block
    if (inner_diameter > 0 && config.contents_probability > 0 &&
        unit(rng) < config.contents_probability) {
      const float ball = between(0.35f, 0.6f) * inner_diameter;
      Eigen::Isometry3f inside = Eigen::Isometry3f::Identity();
      inside.translation() = position + Eigen::Vector3f(0, 0, floor);
      scene.meshes.push_back(MakeSphere(ball));
      scene.placed.push_back({nullptr, inside, id + 1});
      scene.labels.push_back("ball");
      scene.resting_on.push_back(static_cast<int>(id));
      on_table.push_back({position.head<2>(), 0, 0, false, {0, 0}, 0});  // id order: no room
    }
  }
  for (std::size_t i = 0; i < scene.placed.size(); ++i) scene.placed[i].mesh = &scene.meshes[i];

  const float azimuth = between(0, 2 * static_cast<float>(M_PI));
  const float distance = between(config.view.distance_min_m, config.view.distance_max_m) +
                         config.table_size.norm() / 4;
  const Eigen::Vector3f eye(distance * std::cos(azimuth), distance * std::sin(azimuth),
                            between(config.view.height_min_m, config.view.height_max_m));
  scene.camera_from_world = LookAt(eye, Eigen::Vector3f::Zero());
  AFF_ASSIGN_OR_RETURN(const SimulatedFrame frame,
                       SimulateKinect(scene.placed, scene.camera_from_world, config.sensor, rng()));
  AFF_ASSIGN_OR_RETURN(scene.cloud, SimulatedCloud(frame, config.sensor));
  if (config.paint) {
    std::vector<Eigen::Vector3f> base(scene.placed.size() + 1, Eigen::Vector3f::Constant(150.f));
    for (std::size_t id = 2; id < base.size(); ++id) {
      if (unit(rng) < config.paint_grey_probability) {  // white, grey, black: one chromaticity
        base[id] = Eigen::Vector3f::Constant(between(40, 230)) +
                   Eigen::Vector3f(between(-8, 8), between(-8, 8), between(-8, 8));
      } else {
        base[id] = {between(40, 230), between(40, 230), between(40, 230)};
      }
    }
    scene.cloud.rgb.assign(scene.cloud.size(), 0);
    for (std::size_t i = 0; i < scene.cloud.size(); ++i) {
      const std::uint32_t id = scene.cloud.label[i];
      if (id == 0 || id >= base.size()) continue;
      const Eigen::Vector3f c = (base[id] * between(1 - config.paint_noise, 1 + config.paint_noise))
                                    .cwiseMax(0.f)
                                    .cwiseMin(255.f);
      scene.cloud.rgb[i] = (static_cast<std::uint32_t>(c.x()) << 16) |
                           (static_cast<std::uint32_t>(c.y()) << 8) |
                           static_cast<std::uint32_t>(c.z());
    }
  }
  return scene;
}

}  // namespace affordance::core
