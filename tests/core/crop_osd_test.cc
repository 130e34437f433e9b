// Detector-style crops of the labelled mOSD learn frames (real Kinect data; per-point ground
// truth, object = label / 10): isolation reduces a crop to its object, and the crop accuracy of
// `affordance eval --crops` does not regress. Skipped without ../shared/data.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/eval/crop_evaluation.h"
#include "core/io/cloud_reader.h"
#include "core/preprocess/preprocess.h"
#include "core/search/kdtree.h"

namespace affordance::core {
namespace {

namespace fs = std::filesystem;
const std::string kLearn = std::string(SHARED_DATA_DIR) + "/osd/learn";

// Share of `points` whose nearest crop point belongs to object `id`.
double ObjectShare(const Points& points, const Crop& crop, std::uint32_t id) {
  const KdTree tree(crop.points);
  std::size_t hits = 0;
  for (const Point& p : points) {
    float d2 = 0;
    const int i = tree.Nearest(p, &d2);
    hits += i >= 0 && crop.label[i] / 10 == id;
  }
  return points.empty() ? 0.0 : double(hits) / double(points.size());
}

// learn0-learn4 (boxes) and learn40-44 (cylinders): every object, cropped with a 3 cm margin.
TEST(CropOsd, ACropIsReducedToItsObject) {
  if (!fs::exists(kLearn)) GTEST_SKIP() << "mOSD learn data absent: " << kLearn;
  double precision_before = 0, precision_after = 0, recall = 0;
  int objects = 0;
  for (int f : {0, 1, 2, 3, 4, 40, 41, 42, 43, 44}) {
    const std::string frame_name = "learn" + std::to_string(f);
    auto frame = ReadCloudFile(kLearn + "/frames/" + frame_name + ".pcd");
    ASSERT_TRUE(frame.ok()) << frame.status().ToString();
    for (int k = 1;
         fs::exists(kLearn + "/objects/" + frame_name + "_obj" + std::to_string(k) + ".pcd"); ++k) {
      auto clean =
          ReadCloudFile(kLearn + "/objects/" + frame_name + "_obj" + std::to_string(k) + ".pcd");
      ASSERT_TRUE(clean.ok());
      const std::uint32_t id = GroundTruthId(*frame, *clean, 10);
      ASSERT_GT(id, 0u) << frame_name << " object " << k;
      const Crop crop = CropAroundObject(*frame, id, 0.03f, 10);
      Cloud cloud;
      cloud.points = crop.points;
      cloud.width = static_cast<std::uint32_t>(crop.points.size());
      auto preprocessed = Preprocess(cloud, PreprocessConfig{});
      ASSERT_TRUE(preprocessed.ok());
      auto object = IsolateObject(*preprocessed, IsolationConfig{});
      ASSERT_TRUE(object.ok()) << object.status().ToString();
      const double object_voxels = ObjectShare(*preprocessed, crop, id) * preprocessed->size();
      precision_before += ObjectShare(*preprocessed, crop, id);
      precision_after += ObjectShare(object->points, crop, id);
      recall += ObjectShare(object->points, crop, id) * object->points.size() / object_voxels;
      ++objects;
    }
  }
  ASSERT_GE(objects, 20);
  precision_before /= objects;
  precision_after /= objects;
  recall /= objects;
  RecordProperty("precision_after", std::to_string(precision_after));
  EXPECT_LT(precision_before, 0.65);  // the crops hold much besides the object
  EXPECT_GE(precision_after, 0.75) << "before " << precision_before;
  EXPECT_GE(recall, 0.75);
}

// The crop test of `affordance eval --crops` on the objects of every third frame (fast), taught
// on the clean objects of the other frames: isolation's gain must hold.
TEST(CropOsd, CropAccuracyDoesNotRegress) {
  if (!fs::exists(kLearn)) GTEST_SKIP() << "mOSD learn data absent: " << kLearn;
  const std::string index = testing::TempDir() + "/crop_osd_index.csv";
  {
    std::ifstream in(kLearn + "/index.csv");
    std::ofstream out(index);
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    for (int row = 0; std::getline(in, line); ++row) {
      const std::string frame =
          line.substr(line.find('/') + 1, line.find('_') - line.find('/') - 1);
      if (std::stoi(frame.substr(5)) % 3 == 0) out << kLearn << "/" << line << "\n";
    }
  }
  CropEvalOptions options;
  options.frames_dir = kLearn + "/frames";
  options.eval.threads = 2;
  auto report = EvaluateCrops(index, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  ASSERT_GE(report->objects, 25);
  ASSERT_EQ(report->rows.size(), 4u);
  const auto accuracy = [&](const char* queried, bool isolation) {
    for (const CropEvalRow& r : report->rows)
      if (r.queried == queried && r.isolation == isolation) return r.accuracy;
    return -1.0;
  };
  EXPECT_GE(accuracy("clean", true), accuracy("clean", false));  // a clean cut-out: no worse
  EXPECT_GE(accuracy("crop", true), 0.97);                       // 34 of 35 (2026-12-17)
  EXPECT_GT(accuracy("crop", true), accuracy("crop", false));
  EXPECT_TRUE(report->skipped.empty());
}

}  // namespace
}  // namespace affordance::core
