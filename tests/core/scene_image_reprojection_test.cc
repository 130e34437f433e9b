// Re-projection of unorganized frames to their image (core/scene/image_reprojection.h): a real
// mOSD frame and a virtual Kinect frame, stripped of their organization (invalid pixels dropped,
// the points shuffled), come back pixel for pixel; clouds that are not one view of one of the
// cameras do not re-project; and SegmentScene on the stripped frame finds the objects it finds
// on the organized frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/scene/image_reprojection.h"
#include "core/scene/scene.h"
#include "core/virtual_sensor/tabletop_scene.h"

namespace affordance::core::scene_internal {
namespace {

const std::string kLearnFrame = std::string(SHARED_DATA_DIR) + "/osd/learn/frames/learn10.pcd";

// The valid points of an organized frame in a shuffled order; order[k] = the pixel of point k.
Cloud Strip(const Cloud& organized, std::vector<std::uint32_t>* order) {
  order->clear();
  for (std::uint32_t i = 0; i < organized.points.size(); ++i) {
    if (organized.points[i].allFinite()) order->push_back(i);
  }
  std::shuffle(order->begin(), order->end(), std::mt19937(7));
  Cloud flat;
  const bool rgb = organized.rgb.size() == organized.points.size();
  const bool label = organized.label.size() == organized.points.size();
  for (std::uint32_t i : *order) {
    flat.points.push_back(organized.points[i]);
    if (rgb) flat.rgb.push_back(organized.rgb[i]);
    if (label) flat.label.push_back(organized.label[i]);
  }
  flat.width = static_cast<std::uint32_t>(flat.points.size());
  return flat;
}

// The re-projected image holds exactly the organized frame: every pixel's point, colour, label and
// source index.
void ExpectSameImage(const Cloud& organized, const std::vector<std::uint32_t>& order,
                     const ReprojectedFrame& frame) {
  ASSERT_EQ(frame.image.width, organized.width);
  ASSERT_EQ(frame.image.height, organized.height);
  std::vector<std::uint32_t> expected_source(organized.points.size(), ReprojectedFrame::kNoSource);
  for (std::uint32_t k = 0; k < order.size(); ++k) expected_source[order[k]] = k;
  EXPECT_EQ(frame.source, expected_source);
  std::size_t mismatched = 0;
  for (std::size_t i = 0; i < organized.points.size(); ++i) {
    const bool valid = organized.points[i].allFinite();
    if (valid != frame.image.points[i].allFinite() ||
        (valid && frame.image.points[i] != organized.points[i]))
      ++mismatched;
  }
  EXPECT_EQ(mismatched, 0u);
  if (organized.rgb.size() == organized.points.size()) {
    for (std::size_t i = 0; i < organized.points.size(); ++i) {
      if (organized.points[i].allFinite() && frame.image.rgb[i] != organized.rgb[i]) ++mismatched;
    }
    EXPECT_EQ(mismatched, 0u) << "colours";
  }
}

Cloud VirtualKinectFrame() {
  TabletopSceneConfig config;
  config.min_objects = config.max_objects = 5;
  config.paint = true;
  StatusOr<TabletopScene> scene = GenerateTabletopScene(config, 3);
  EXPECT_TRUE(scene.ok()) << scene.status().ToString();
  return scene.ok() ? std::move(scene->cloud) : Cloud{};
}

TEST(ImageReprojection, AStrippedRealKinectFrameComesBackPixelForPixel) {
  if (!std::filesystem::exists(kLearnFrame)) GTEST_SKIP() << "mOSD frame absent: " << kLearnFrame;
  StatusOr<Cloud> organized = ReadCloudFile(kLearnFrame);
  ASSERT_TRUE(organized.ok()) << organized.status().ToString();
  ASSERT_TRUE(organized->organized());
  std::vector<std::uint32_t> order;
  const std::optional<ReprojectedFrame> frame = ReprojectToImage(Strip(*organized, &order));
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->camera.intrinsics.fx, 525.0f);  // OpenNI's registered depth camera
  ExpectSameImage(*organized, order, *frame);
}

TEST(ImageReprojection, AStrippedVirtualKinectFrameComesBackUnderTheDepthCamera) {
  const Cloud organized = VirtualKinectFrame();
  ASSERT_TRUE(organized.organized());
  std::vector<std::uint32_t> order;
  const std::optional<ReprojectedFrame> frame = ReprojectToImage(Strip(organized, &order));
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->camera.intrinsics.fx, CameraIntrinsics::KinectV1().fx);
  ExpectSameImage(organized, order, *frame);
}

TEST(ImageReprojection, CloudsThatAreNotOneViewOfTheCamerasDoNotReproject) {
  const Cloud organized = VirtualKinectFrame();
  std::vector<std::uint32_t> order;
  const Cloud flat = Strip(organized, &order);
  EXPECT_FALSE(ReprojectToImage(organized).has_value()) << "organized already";
  EXPECT_FALSE(ReprojectToImage(Cloud{}).has_value()) << "no point";

  Cloud moved = flat;  // a view moved 1 cm sideways: off the pixel grid
  for (Point& p : moved.points) p.x() += 0.01f;
  EXPECT_FALSE(ReprojectToImage(moved).has_value());

  Cloud two_views = flat;  // the same view twice: two points per pixel
  two_views.points.insert(two_views.points.end(), flat.points.begin(), flat.points.end());
  two_views.width = static_cast<std::uint32_t>(two_views.points.size());
  two_views.rgb.clear();
  two_views.label.clear();
  EXPECT_FALSE(ReprojectToImage(two_views).has_value());

  Cloud behind = flat;  // a point behind the camera
  behind.points.push_back(Point(0, 0, -1));
  behind.width += 1;
  behind.rgb.clear();
  behind.label.clear();
  EXPECT_FALSE(ReprojectToImage(behind).has_value());

  ReprojectionOptions other;  // a camera the frame was not taken with
  other.cameras = {{CameraIntrinsics{365.f, 365.f, 255.5f, 211.5f}, 512, 424}};
  EXPECT_FALSE(ReprojectToImage(flat, other).has_value());
}

// Objects as sets of pixels of the organized frame, largest first.
std::vector<std::vector<std::uint32_t>> AsPixels(const std::vector<SceneObject>& objects,
                                                 const std::vector<std::uint32_t>& order) {
  std::vector<std::vector<std::uint32_t>> pixels;
  for (const SceneObject& o : objects) {
    std::vector<std::uint32_t> p;
    for (std::uint32_t k : o.indices) p.push_back(order[k]);
    std::sort(p.begin(), p.end());
    pixels.push_back(std::move(p));
  }
  return pixels;
}

TEST(ImageReprojection, SegmentingTheStrippedFrameFindsTheOrganizedFramesObjects) {
  const Cloud organized = VirtualKinectFrame();
  StatusOr<std::vector<SceneObject>> reference = ExtractObjects(organized);
  ASSERT_TRUE(reference.ok()) << reference.status().ToString();
  ASSERT_GE(reference->size(), 3u);
  std::vector<std::uint32_t> order;
  const Cloud flat = Strip(organized, &order);
  StatusOr<std::vector<SceneObject>> reprojected = ExtractObjects(flat);
  ASSERT_TRUE(reprojected.ok()) << reprojected.status().ToString();
  std::vector<std::vector<std::uint32_t>> expected;
  for (const SceneObject& o : *reference) expected.push_back(o.indices);
  EXPECT_EQ(AsPixels(*reprojected, order), expected);
  for (const SceneObject& o : *reprojected) {
    EXPECT_TRUE(std::is_sorted(o.indices.begin(), o.indices.end()));
  }

  // Off the grid the frame is segmented unorganized, as with re-projection off.
  Cloud moved = flat;
  for (Point& p : moved.points) p.x() += 0.01f;
  SceneConfig off;
  off.reproject_unorganized = false;
  StatusOr<std::vector<SceneObject>> fallback = ExtractObjects(moved);
  StatusOr<std::vector<SceneObject>> unorganized = ExtractObjects(moved, off);
  ASSERT_TRUE(fallback.ok() && unorganized.ok());
  ASSERT_EQ(fallback->size(), unorganized->size());
  for (std::size_t k = 0; k < fallback->size(); ++k) {
    EXPECT_EQ((*fallback)[k].indices, (*unorganized)[k].indices);
  }
}

}  // namespace
}  // namespace affordance::core::scene_internal
