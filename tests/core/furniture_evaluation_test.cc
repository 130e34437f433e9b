// The furniture evaluation on a small configuration (two learn rooms, one validation room, a
// quarter-resolution sensor pair so that it runs in seconds): every row asks every described
// piece of its set, the majority baseline answers what an independent count of the taught labels
// says, and the options are validated.
#include "core/eval/furniture_evaluation.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace affordance::core {
namespace {

FurnitureEvalOptions SmallOptions() {
  FurnitureEvalOptions o;
  o.learn.count = 2;
  o.validation.count = 1;
  o.folds = 2;
  o.teach_views = 1;
  for (FurnitureRoomConfig* rooms : {&o.learn.rooms, &o.validation.rooms}) {
    rooms->min_wall_pieces = rooms->max_wall_pieces = 3;
    rooms->table_probability = 0;
  }
  // Quarter resolution, the same fields of view.
  o.sensor_a.kinect.size = {160, 120};
  o.sensor_a.kinect.intrinsics = {575.8f / 4, 575.8f / 4, 39.5f, 29.5f};
  o.sensor_a.kinect.noise_correlation_px = 1;
  o.sensor_b.kind = DepthSensorKind::kTimeOfFlight;
  o.sensor_b.tof.size = {128, 106};
  o.sensor_b.tof.intrinsics = {365.f / 4, 365.f / 4, 63.5f, 52.5f};
  o.min_points = 40;
  o.eval.pipeline.preprocess.voxel_leaf_m = 0.03f;
  o.coarse_voxel_leaf_m = 0.05f;
  return o;
}

TEST(FurnitureEvaluationTest, RowsAskEveryPieceAndTheMajorityBaselineMatchesTheTaughtLabels) {
  auto report = EvaluateFurniture(SmallOptions());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  for (const FurnitureSetReport* set : {&report->learn, &report->validation}) {
    EXPECT_GT(set->pieces, 3) << set->name;
    int counted = 0;
    for (const auto& [label, n] : set->label_counts) counted += n;
    EXPECT_GE(counted, set->pieces)
        << set->name;  // rendered pieces; all but failed descriptions are asked
    bool has_primgeom = false, has_clean = false;
    for (const FurnitureEvalRow& row : set->rows) {
      EXPECT_EQ(row.n, set->pieces) << set->name << " " << row.method;
      EXPECT_NEAR(row.accuracy, double(row.correct) / row.n, 1e-12);
      has_primgeom = has_primgeom || row.method == "primgeom";
      has_clean = has_clean || row.queried == "clean";
    }
    EXPECT_TRUE(has_primgeom && has_clean) << set->name;
  }
  // Validation is taught every learn piece: the majority answer is the learn set's commonest label.
  const auto& learn = report->learn.label_counts;
  const std::string commonest =
      std::max_element(learn.begin(), learn.end(), [](const auto& a, const auto& b) {
        return a.second < b.second;
      })->first;
  const auto& validation = report->validation;
  const auto hit = validation.label_counts.find(commonest);
  const int expected = hit == validation.label_counts.end() ? 0 : hit->second;
  const FurnitureEvalRow& majority = validation.rows.front();
  ASSERT_EQ(majority.method, "majority");
  EXPECT_EQ(majority.correct, expected);
  // Every piece is a drawer, a door or window, or rigid: the three labels of the study.
  for (const auto& [label, n] : validation.label_counts)
    EXPECT_TRUE(label == "grab_pull" || label == "grab_push" || label == "rigid") << label;
}

TEST(FurnitureEvaluationTest, RejectsOverlappingSeedRangesAndBadFolds) {
  FurnitureEvalOptions o = SmallOptions();
  o.validation.first_seed = 2;  // learn is seeds 1-2
  EXPECT_EQ(EvaluateFurniture(o).status().code(), StatusCode::kInvalidArgument);
  o = SmallOptions();
  o.folds = 3;  // more folds than learn rooms
  EXPECT_FALSE(o.Validate().ok());
  o = SmallOptions();
  o.teach_views = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = SmallOptions();
  o.sensor_b.tof.dropout = 2;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace affordance::core
