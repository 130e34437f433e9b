// Regression guard on the 25 held-out mOSD validation frames (../shared/data/osd/validation,
// report-only data: nothing is tuned here). Fails when the default SceneConfig recovers fewer
// validation objects at IoU >= 0.5 than the figure published in docs/EVALUATION.md
// ("Raw scenes: validation": 177 of 203, with the bulge veto the tuning set chose; 178 without
// it) or leaves more than its 12 under-segmented or 21 over-segmented ones.
// Skipped without the data.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/eval/scene_evaluation.h"
#include "core/io/cloud_reader.h"
#include "core/scene/scene.h"
#include "core/scene/segmentation_metrics.h"

namespace affordance::core {
namespace {

const std::string kManifest = std::string(SHARED_DATA_DIR) + "/osd/validation/frames.csv";

TEST(SceneValidation, RecallOnHeldOutFramesDoesNotDrop) {
  if (!std::filesystem::exists(kManifest))
    GTEST_SKIP() << "validation frames absent: " << kManifest;
  StatusOr<std::vector<std::string>> frames = ReadSceneManifest(kManifest);
  ASSERT_TRUE(frames.ok()) << frames.status().ToString();
  ASSERT_EQ(frames->size(), 25u);
  SegmentationMetrics total;
  for (const std::string& path : *frames) {
    StatusOr<Cloud> cloud = ReadCloudFile(path);
    ASSERT_TRUE(cloud.ok()) << path << ": " << cloud.status().ToString();
    ASSERT_EQ(cloud->label.size(), cloud->points.size()) << path;
    for (std::size_t i = 0; i < cloud->points.size(); ++i) {  // truth where the sensor saw
      if (!cloud->points[i].allFinite()) cloud->label[i] = 0;
    }
    StatusOr<std::vector<SceneObject>> objects = ExtractObjects(*cloud);
    ASSERT_TRUE(objects.ok()) << path << ": " << objects.status().ToString();
    total.Add(EvaluateSegmentation(cloud->label, *objects));
  }
  EXPECT_EQ(total.gt_objects, 203);
  EXPECT_GE(total.recovered, 177) << "recall@0.5 " << total.recall();
  EXPECT_LE(total.under_segmented, 12);
  EXPECT_LE(total.over_segmented, 21);
}

}  // namespace
}  // namespace affordance::core
