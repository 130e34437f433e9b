#pragma once
// `affordance eval --furniture`: furniture taught from fused scans of one sensor and asked with
// single views of another, handed over as a detector's box crop (all SYNTHETIC: procedural rooms,
// core/virtual_sensor/furniture_room.h, through the virtual sensors). Every piece of every room
// (drawers, doors, windows, cupboard doors, cabinet bodies, beds, sofas, tables, chairs; floor
// and walls are never asked) is
//  - taught from `teach_views` views of sensor A fused (its ground-truth points of each view,
//    merged in the first view's camera frame: a fused scan, clean);
//  - asked with one view from another pose, by sensor A and by sensor B: the points of the frame
//    inside the piece's ground-truth box (camera axes) grown by margin_m (the piece plus floor,
//    wall and neighbours), and, as the reference, its ground-truth points alone (clean).
// Two room sets, never mixed: `learn` (for tuning: cross-validated, folds split by room) and
// `validation` (for reporting: taught on every learn room, asked on the validation rooms, other
// seeds and, by default, other room and furniture sizes).
// Rows per set: the product pipeline with isolation off and on, A->A and A->B; the clean A->B
// reference; baselines in the same run (always the most common taught label; the study's PrimGeom
// similarity, thesis Section 4.2.2 method 3); and the choices issue 12 asks to measure (the
// descriptor's absolute-size block off; a voxel leaf above both sensors' point spacing; the
// surface split of the crops' image patches, core/pipeline/surface_split.h; teaching with context:
// taught the crop of the first teaching view, so that taught and asked clouds look alike; the
// fused scans taught together with partial views synthesised from them).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/eval/crop_evaluation.h"
#include "core/eval/evaluation.h"
#include "core/virtual_sensor/depth_sensor.h"
#include "core/virtual_sensor/furniture_room.h"
#include "core/virtual_sensor/view_sampling.h"

namespace affordance::core {

struct FurnitureRoomSet {
  FurnitureRoomConfig rooms;
  std::uint64_t first_seed = 1;
  int count = 10;
};

struct FurnitureEvalOptions {
  EvalOptions eval;  // the product's pipeline and learner
  FurnitureRoomSet learn;
  FurnitureRoomSet validation;
  DepthSensorConfig sensor_a;  // teaches; default Kinect v1
  DepthSensorConfig sensor_b;  // asks; default time-of-flight
  int teach_views = 3;
  ViewRange view = ViewSamplingConfig{}.furniture;
  float margin_m = 0.10f;
  int folds = 5;                      // learn set, by room
  std::size_t min_points = 150;       // a piece with fewer points in a view is not asked
  float coarse_voxel_leaf_m = 0.02f;  // the density-normalisation row
  // The synthesised-views row: each fused scan also taught as the views (hidden point removal,
  // core/eval/sensor_model.h) from its first teaching camera turned by these angles about the
  // vertical axis through the scan's centroid.
  std::vector<float> synthesised_view_angles_deg = {-30.f, 30.f};

  // Defaults: validation rooms from seed 1001, rooms and furniture 15% larger.
  FurnitureEvalOptions();
  Status Validate() const;
};

struct FurnitureEvalRow {
  std::string method;   // product | majority | primgeom | no-absolute-size | voxel-2cm |
                        // surface split
  std::string sensors;  // A->A | A->B
  std::string queried;  // crop | clean
  bool isolation = false;
  int correct = 0, n = 0;
  double accuracy = 0;
};

struct FurnitureSetReport {
  std::string name;  // learn | validation
  int rooms = 0, pieces = 0, skipped_pieces = 0;
  std::map<std::string, int> label_counts;     // of the asked pieces
  double taught_points = 0, asked_points = 0;  // means, raw (before the voxel grid)
  double crop_share_a = 0, crop_share_b = 0;   // the piece's share of its crop, mean
  IsolationSummary isolation_b;        // what isolation keeps of the B crops (crop_evaluation.h)
  IsolationSummary isolation_b_split;  // the same with the surface split (surface_split.h)
  std::vector<FurnitureEvalRow> rows;
  std::vector<std::string> wrong;  // product A->B crop with isolation: "truth -> answer xN"
};

struct FurnitureEvalReport {
  FurnitureSetReport learn, validation;
  std::vector<std::string> skipped;  // pieces that could not be described, with the reason
  double seconds = 0;
};

StatusOr<FurnitureEvalReport> EvaluateFurniture(const FurnitureEvalOptions& options);

}  // namespace affordance::core
