// Whole-frame evaluation of ExtractObjects on the 45 labelled mOSD "learn" frames (real Kinect
// data, per-point ground truth: object k = label / 10, see core/scene/segmentation_metrics.h).
// Prints per-frame and total figures; asserts recall at IoU >= 0.5 of at least 90%.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/scene/scene.h"
#include "core/scene/segmentation_metrics.h"

namespace affordance::core {
namespace {

namespace fs = std::filesystem;
const std::string kFrames = std::string(SHARED_DATA_DIR) + "/osd/learn/frames";

// The frame with ground truth only where the sensor saw something.
bool LoadFrame(const std::string& path, Cloud* cloud) {
  StatusOr<Cloud> read = ReadCloudFile(path);
  if (!read.ok() || read->label.size() != read->points.size()) return false;
  *cloud = std::move(read).value();
  for (std::size_t i = 0; i < cloud->points.size(); ++i) {
    if (!cloud->points[i].allFinite()) cloud->label[i] = 0;
  }
  return true;
}

std::vector<std::string> FramePaths() {
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(kFrames)) {
    if (entry.path().extension() == ".pcd") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(SceneOsdEvaluation, RecoversAtLeastNinetyPercentOfLabelledObjects) {
  if (!fs::exists(kFrames)) GTEST_SKIP() << "mOSD frames absent: " << kFrames;
  const std::vector<std::string> paths = FramePaths();
  ASSERT_EQ(paths.size(), 45u);
  SegmentationMetrics total;
  double seconds = 0;
  for (const std::string& path : paths) {
    Cloud cloud;
    ASSERT_TRUE(LoadFrame(path, &cloud)) << path;
    ASSERT_EQ(cloud.points.size(), 640u * 480u);
    const auto start = std::chrono::steady_clock::now();
    auto objects = ExtractObjects(cloud);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(objects.ok()) << path << ": " << objects.status().ToString();
    for (const SceneObject& o : *objects) {
      ASSERT_TRUE(std::all_of(o.indices.begin(), o.indices.end(), [&](std::uint32_t i) {
        return i < cloud.points.size() && cloud.points[i].allFinite();
      }));
    }
    const SegmentationMetrics m = EvaluateSegmentation(cloud.label, *objects);
    std::printf("%-12s gt %2d pred %2d recovered %2d over %d under %d fp %d  iou",
                fs::path(path).filename().c_str(), m.gt_objects, m.predicted, m.recovered,
                m.over_segmented, m.under_segmented, m.false_positives);
    for (double iou : m.best_iou) std::printf(" %.2f", iou);
    std::printf("\n");
    total.Add(m);
  }
  std::printf(
      "TOTAL frames %zu gt objects %d predicted %d recovered %d recall@0.5 %.3f "
      "over-segmented %d under-segmented %d false-positives %d  %.1f ms/frame\n",
      paths.size(), total.gt_objects, total.predicted, total.recovered, total.recall(),
      total.over_segmented, total.under_segmented, total.false_positives,
      1000.0 * seconds / static_cast<double>(paths.size()));
  // Concave-junction splitting separates stacked and touching objects; occlusion merging
  // re-joins objects cut by an occluder (see core/scene/scene.h).
  EXPECT_GE(total.recall(), 0.9);
}

}  // namespace
}  // namespace affordance::core
