#pragma once
// Generated table-top scenes for testing: a table with boxes, cylinders and open containers (mugs,
// pots, bowls, some holding a ball) placed on it, some stacked on a box, occluding each other from
// the sensor's view, rendered by the virtual Kinect with per-point ground truth as in mOSD
// (Cloud::label: 0 no object, 1 the table, 2.. objects).
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud.h"
#include "core/status.h"
#include "core/virtual_sensor/kinect_model.h"
#include "core/virtual_sensor/triangle_mesh.h"
#include "core/virtual_sensor/view_sampling.h"

namespace affordance::core {

struct TabletopSceneConfig {
  int min_objects = 2, max_objects = 5;
  Eigen::Vector2f table_size{1.2f, 0.8f};  // x, y; the top at z = 0
  float box_side_min_m = 0.06f, box_side_max_m = 0.3f;
  float box_height_min_m = 0.04f, box_height_max_m = 0.12f;
  float cylinder_diameter_min_m = 0.06f, cylinder_diameter_max_m = 0.2f;
  float cylinder_height_min_m = 0.06f, cylinder_height_max_m = 0.2f;
  float stack_probability = 0.3f;  // an object goes on top of an earlier box
  // A box is flat (a book: height in [flat_height_min_m, flat_height_max_m]) with this
  // probability; flat boxes stack like the others (a book lying on a book).
  float flat_box_probability = 0.0f;
  float flat_height_min_m = 0.015f, flat_height_max_m = 0.04f;
  // A cylinder stacked on a box lies on its side with this probability (a can lying on a box),
  // its axis along the box's longer side; its ends may reach beyond the box.
  float lying_probability = 0.0f;
  // An object not stacked is set flush against a side of an earlier box standing on the table
  // (yaw within touch_turn_deg of its, gap touch_gap_m), the touching pairs of crowded scenes.
  float touch_probability = 0.0f;
  float touch_gap_m = 0.002f;
  float touch_turn_deg = 20.0f;
  // A round object is an open container with this probability instead of a closed cylinder: a
  // mug (MakeMug, the handle reaching 0.3 of the diameter out, turned at random), a pot
  // (MakePot, the cylinder's size) or a bowl (MakeBowl, 1.6 times the cylinder's diameter, 0.35
  // to 0.5 of that high), a third each, walls container_wall_m thick. Containers never lie on
  // their side and nothing stands on them; with contents_probability one holds a ball
  // (MakeSphere, 0.35 to 0.6 of its inner diameter, resting on its inside floor: fruit in a bowl),
  // labelled as its own object resting on the container.
  float container_probability = 0.0f;
  float contents_probability = 0.0f;
  float container_wall_m = 0.004f;
  // Paint: every object a random colour (uniform RGB in [40, 230]; with paint_grey_probability a
  // grey of random brightness instead, so that colour does not tell all objects apart), the table
  // grey, each point's brightness scaled by 1 +- paint_noise; off: Cloud::rgb stays empty.
  bool paint = false;
  float paint_noise = 0.1f;
  float paint_grey_probability = 0.5f;
  ViewRange view{0.3f, 0.6f, 0.6f, 0.9f};  // from the table's centre
  KinectModelConfig sensor;

  Status Validate() const;
};

struct TabletopScene {
  std::vector<TriangleMesh> meshes;  // the table first
  std::vector<PlacedMesh> placed;    // id = index + 1
  std::vector<std::string> labels;   // per id - 1: "table", "box", "cylinder", "mug", "pot",
                                     // "bowl" or "ball"
  std::vector<int> resting_on;       // per id - 1: the id it stands on (0 for the table itself)
  Eigen::Isometry3f camera_from_world = Eigen::Isometry3f::Identity();
  Cloud cloud;  // organized 640x480, label = id per point
};

// Objects never overlap on the table (footprint circles are kept apart); stacked objects stand
// on the top face of the box below and fit on it. Deterministic for a seed.
StatusOr<TabletopScene> GenerateTabletopScene(const TabletopSceneConfig& config,
                                              std::uint64_t seed);

}  // namespace affordance::core
