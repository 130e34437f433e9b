// The large-object profile's gate (core/pipeline/large_object_profile.h): the robust extent
// against boxes of known size in known poses; furniture of rendered rooms (ground truth: the
// rendered piece's points and its box crop) takes the profile, table-top objects (real mOSD
// objects and crops, rendered table-top scenes) do not; ConfigFor swaps exactly the profile's keys.
#include "core/pipeline/large_object_profile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "core/eval/crop_evaluation.h"
#include "core/io/cloud_reader.h"
#include "core/pipeline/pipeline.h"
#include "core/virtual_sensor/furniture_room.h"
#include "core/virtual_sensor/tabletop_scene.h"

namespace affordance::core {
namespace {

namespace fs = std::filesystem;

// Points uniform in an axis-aligned box of the given sides, centred on the origin.
Cloud BoxCloud(const Eigen::Vector3f& sides, int n, const Eigen::Isometry3f& pose) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  Cloud cloud;
  for (int i = 0; i < n; ++i)
    cloud.points.push_back(pose *
                           Point(u(rng) * sides.x(), u(rng) * sides.y(), u(rng) * sides.z()));
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  return cloud;
}

// The points of `crop` that belong to the object labelled `id` (its ground truth).
Points ObjectPointsOf(const Crop& crop, std::uint32_t id) {
  Points object;
  for (std::size_t i = 0; i < crop.points.size(); ++i)
    if (crop.label[i] == id) object.push_back(crop.points[i]);
  return object;
}

Cloud Unorganized(Points points) {
  Cloud cloud;
  cloud.points = std::move(points);
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  return cloud;
}

TEST(LargeObjectProfileTest, RobustExtentOfAKnownBoxInAnyPose) {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.rotate(Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()));
  pose.translation() = Eigen::Vector3f(0.4f, -0.2f, 2.5f);
  const Eigen::Vector3f sides(1.0f, 0.3f, 0.1f);
  // Uniform along the long side: its 5th-95th percentile spread is 0.9 of it.
  for (const Eigen::Isometry3f& p : {Eigen::Isometry3f(Eigen::Isometry3f::Identity()), pose})
    EXPECT_NEAR(LargestRobustExtent(BoxCloud(sides, 20000, p).points), 0.9f, 0.01f);
  // Non-finite points are ignored; fewer than 3 finite points measure 0.
  Cloud with_nan = BoxCloud(sides, 5000, pose);
  with_nan.points.insert(with_nan.points.begin(), 3000, Point::Constant(std::nanf("")));
  EXPECT_NEAR(LargestRobustExtent(with_nan.points), 0.9f, 0.02f);
  EXPECT_EQ(LargestRobustExtent({Point(0, 0, 1), Point(5, 0, 1)}), 0.f);
}

TEST(LargeObjectProfileTest, ValidateNamesTheKey) {
  LargeObjectProfile bad;
  bad.min_extent_m = 0;
  EXPECT_EQ(bad.Validate().message(), "large_objects.min_extent_m: must be > 0");
  bad = {};
  bad.max_background_planes = -1;
  EXPECT_FALSE(bad.Validate().ok());
  bad = {};
  bad.crop_box_margin_m = -0.1f;
  EXPECT_EQ(bad.Validate().message(), "large_objects.crop_box_margin_m: must lie in [0, 1]");
  PipelineConfig pipeline;
  pipeline.large_objects.voxel_leaf_m = std::nanf("");
  EXPECT_EQ(pipeline.Validate().message(), "pipeline.large_objects.voxel_leaf_m: must be >= 0");
}

// Every piece of two rendered learn rooms, asked as the furniture evaluation asks it (one view
// by the Kinect and by the time-of-flight camera; its ground-truth points and its box crop grown
// by 10 cm), takes the profile.
TEST(LargeObjectProfileTest, FurniturePiecesAndTheirCropsTakeTheProfile) {
  const LargeObjectProfile profile;
  DepthSensorConfig tof;
  tof.kind = DepthSensorKind::kTimeOfFlight;
  int asked = 0;
  float smallest_piece = 1e9f;
  for (std::uint64_t seed : {1u, 2u}) {
    const auto room = GenerateFurnitureRoom({}, seed);
    ASSERT_TRUE(room.ok());
    for (std::uint32_t id = kWallInstance + 1; id <= room->instances.size(); ++id) {
      const auto pose = InstanceViews(*room, id, 1, ViewSamplingConfig{}.furniture, 11 * id);
      ASSERT_TRUE(pose.ok());
      for (const DepthSensorConfig& sensor : {DepthSensorConfig{}, tof}) {
        const auto view = RenderRoomView(*room, pose->front(), sensor, id);
        ASSERT_TRUE(view.ok());
        const Crop crop = CropAroundObject(*view, id, 0.10f, 1);
        const Points piece = ObjectPointsOf(crop, id);
        if (piece.size() < 150) continue;  // the evaluation does not ask these
        const std::string what = std::string(FurnitureKindName(room->instances[id - 1].kind)) +
                                 " " + std::to_string(id) + " of room " + std::to_string(seed);
        EXPECT_TRUE(TakesLargeObjectProfile(crop.image, profile)) << what << " (crop)";
        EXPECT_TRUE(TakesLargeObjectProfile(Unorganized(piece), profile)) << what;
        smallest_piece = std::min(smallest_piece, LargestRobustExtent(piece));
        ++asked;
      }
    }
  }
  ASSERT_GE(asked, 20);
  std::printf("%d furniture views: smallest piece extent %.3f m\n", asked, smallest_piece);
}

// Objects of rendered table-top scenes (boxes up to 0.3 m a side), whole and as their box crops
// grown by 3 cm (the table around them), keep the configuration.
TEST(LargeObjectProfileTest, RenderedTabletopObjectsAndCropsKeepTheConfiguration) {
  const LargeObjectProfile profile;
  int objects = 0;
  float largest = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto scene = GenerateTabletopScene({}, seed);
    ASSERT_TRUE(scene.ok());
    for (std::uint32_t id = 2; id <= scene->placed.size(); ++id) {
      const Crop crop = CropAroundObject(scene->cloud, id, 0.03f, 1);
      const Points object = ObjectPointsOf(crop, id);
      if (object.size() < 100) continue;
      EXPECT_FALSE(TakesLargeObjectProfile(crop.image, profile)) << "scene " << seed << " " << id;
      EXPECT_FALSE(TakesLargeObjectProfile(Unorganized(object), profile));
      largest = std::max(largest, LargestRobustExtent(crop.points));
      ++objects;
    }
  }
  ASSERT_GE(objects, 12);
  std::printf("%d table-top crops: largest extent %.3f m\n", objects, largest);
}

// Real Kinect objects: the mOSD cut-outs of tests/data/osd_sample, and (with ../shared/data) the
// crops of ten learn frames as `affordance eval --crops` makes them.
TEST(LargeObjectProfileTest, RealTabletopObjectsAndCropsKeepTheConfiguration) {
  const LargeObjectProfile profile;
  int clouds = 0;
  for (const auto& entry : fs::directory_iterator(std::string(TEST_DATA_DIR) + "/osd_sample")) {
    if (entry.path().extension() != ".pcd") continue;
    const auto cloud = ReadCloudFile(entry.path().string());
    ASSERT_TRUE(cloud.ok()) << entry.path();
    EXPECT_FALSE(TakesLargeObjectProfile(*cloud, profile)) << entry.path();
    ++clouds;
  }
  ASSERT_GE(clouds, 8);
  const std::string learn = std::string(SHARED_DATA_DIR) + "/osd/learn";
  if (!fs::exists(learn)) GTEST_SKIP() << "mOSD learn data absent: " << learn;
  float largest = 0;
  for (int f : {0, 1, 2, 3, 4, 40, 41, 42, 43, 44}) {
    const auto frame = ReadCloudFile(learn + "/frames/learn" + std::to_string(f) + ".pcd");
    ASSERT_TRUE(frame.ok());
    for (std::uint32_t id = 1; id < 20; ++id) {
      const Crop crop = CropAroundObject(*frame, id, 0.03f, 10);
      if (crop.points.size() < 100) continue;
      EXPECT_FALSE(TakesLargeObjectProfile(crop.image, profile)) << "learn" << f << " " << id;
      largest = std::max(largest, LargestRobustExtent(crop.points));
    }
  }
  std::printf("mOSD crops: largest extent %.3f m\n", largest);
}

TEST(LargeObjectProfileTest, ConfigForSwapsOnlyTheProfileKeysOfALargeCloud) {
  PipelineConfig given;
  const Cloud large = BoxCloud({1.2f, 0.5f, 0.4f}, 4000, Eigen::Isometry3f::Identity());
  const Cloud small = BoxCloud({0.2f, 0.1f, 0.1f}, 4000, Eigen::Isometry3f::Identity());
  const PipelineConfig l = ConfigFor(large, given);
  EXPECT_FALSE(l.large_objects.enabled);
  EXPECT_FLOAT_EQ(l.preprocess.voxel_leaf_m, given.large_objects.voxel_leaf_m);
  EXPECT_EQ(l.isolation.max_background_planes, given.large_objects.max_background_planes);
  EXPECT_EQ(l.isolation.surfaces.enabled, given.large_objects.surface_split);
  EXPECT_EQ(l.descriptor.absolute_size, given.large_objects.absolute_size);
  EXPECT_FLOAT_EQ(l.isolation.surfaces.box_margin_m, given.large_objects.crop_box_margin_m);
  EXPECT_EQ(l.primgeom.cluster_tolerance_m, given.primgeom.cluster_tolerance_m);
  const PipelineConfig s = ConfigFor(small, given);
  EXPECT_FALSE(s.large_objects.enabled);
  EXPECT_FLOAT_EQ(s.preprocess.voxel_leaf_m, given.preprocess.voxel_leaf_m);
  EXPECT_EQ(s.descriptor.absolute_size, given.descriptor.absolute_size);
  EXPECT_FLOAT_EQ(s.isolation.surfaces.box_margin_m, given.isolation.surfaces.box_margin_m);
  given.large_objects.enabled = false;
  EXPECT_FLOAT_EQ(ConfigFor(large, given).preprocess.voxel_leaf_m, given.preprocess.voxel_leaf_m);
  // Described with a profile that drops absolute size: the large cloud's descriptor carries none,
  // the small one's does.
  PipelineConfig no_size;
  no_size.large_objects.absolute_size = false;
  const auto large_rep = Describe(large, no_size);
  const auto small_rep = Describe(small, no_size);
  ASSERT_TRUE(large_rep.ok() && small_rep.ok());
  EXPECT_EQ(large_rep->descriptor[0], 0.f);
  EXPECT_NEAR(small_rep->descriptor[0], std::log(0.18f), 0.05f);
}

}  // namespace
}  // namespace affordance::core
