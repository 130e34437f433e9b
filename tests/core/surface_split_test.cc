// The surface split on organized crops of known make-up: a drawer front between two coplanar
// neighbours with a floor below (synthetic image, every pixel's origin known), and drawer crops of
// a generated furniture room seen by the virtual time-of-flight camera, judged against the
// rendered ground truth (the instance id of every pixel).
#include "core/pipeline/surface_split.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/eval/crop_evaluation.h"
#include "core/virtual_sensor/furniture_room.h"

namespace affordance::core {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 60 x 60 patch seen from the origin along +z at 2 m, 5 mm pixels: rows 0-44 are three
// drawer fronts (rows 0-13, 15-29, 31-44; labels 3, 4, 5) at z = 2.0, split by one-pixel gaps
// where the body 2 cm behind shows (label 6); rows 45-59 the floor (label 1), a horizontal plane
// leaving the fronts' foot towards the camera. 1 mm noise.
Cloud ThreeFrontsAndFloor() {
  Cloud patch;
  patch.width = patch.height = 60;
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 0.001f);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) {
      const float u = 0.005f * float(x - 30);
      if (y < 45) {
        const bool gap = y == 14 || y == 30;
        patch.points.emplace_back(u, 0.005f * float(y - 30), (gap ? 2.02f : 2.f) + noise(rng));
        patch.label.push_back(gap ? 6 : y < 14 ? 3 : y < 30 ? 4 : 5);
      } else {
        // The floor y = 0.075 m, from z = 2.0 towards the camera.
        patch.points.emplace_back(u, 0.075f + noise(rng), 2.f - 0.01f * float(y - 44));
        patch.label.push_back(1);
      }
    }
  return patch;
}

TEST(SurfaceSplitTest, KeepsTheCentredFrontAndDropsItsNeighboursAndTheFloor) {
  const Cloud patch = ThreeFrontsAndFloor();
  SurfaceSplitConfig config;
  config.enabled = true;
  config.normal_window_px = 2;  // 1 mm noise: a short window suffices
  const auto split = SplitSurfaces(patch, config);
  ASSERT_TRUE(split.ok()) << split.status().ToString();
  EXPECT_FALSE(split->fell_back);
  std::size_t kept_centre = 0, kept_other = 0;
  for (const Point& p : split->points) {
    const int y = static_cast<int>(std::lround(p.y() / 0.005f)) + 30;
    (p.z() > 1.99f && p.z() < 2.01f && y >= 15 && y <= 29 ? kept_centre : kept_other)++;
  }
  // Most of the middle front (its rows next to the gaps carry tilted normals and are not flat),
  // nothing of its neighbours, the gaps or the floor.
  EXPECT_GE(kept_centre, 15u * 60u / 2);
  EXPECT_EQ(kept_other, 0u);
  EXPECT_GE(split->dropped_surfaces, 3);
}

TEST(SurfaceSplitTest, WithoutGapsEverythingIsOneSurfaceAndStaysWhole) {
  Cloud patch = ThreeFrontsAndFloor();
  for (std::size_t i = 0; i < patch.points.size(); ++i)
    if (patch.label[i] == 6) patch.points[i].z() = 2.f;
  // The floor's crease is the only break: drop the floor, so the three fronts are one surface
  // that reaches the edge and is the centre surface: all of it is kept.
  for (std::size_t i = 0; i < patch.points.size(); ++i)
    if (patch.label[i] == 1) patch.points[i] = Point::Constant(kNaN);
  SurfaceSplitConfig config;
  const auto split = SplitSurfaces(patch, config);
  ASSERT_TRUE(split.ok());
  EXPECT_EQ(split->points.size(), 45u * 60u);
  EXPECT_FALSE(split->fell_back);
  EXPECT_EQ(split->dropped_surfaces, 0);
}

// The crop box prior: a drawer front flush with its neighbours (one plane, no gap: one surface)
// framed by a detector's box, the crop that box grown by 5 cm on every side. The split alone keeps
// the whole plane; with box_margin_m = 5 cm it keeps the front.
TEST(SurfaceSplitTest, TheCropBoxPriorCutsAFlushFrontFromItsNeighbours) {
  // 60 x 40 pixels of 5 mm at z = 2 m: the front is columns 10-49, rows 10-29 (the box); the
  // 10 pixels around it are the neighbours' fronts in the same plane.
  Cloud patch;
  patch.width = 60;
  patch.height = 40;
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.f, 0.001f);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x) {
      patch.points.emplace_back(0.005f * float(x - 30), 0.005f * float(y - 20), 2.f + noise(rng));
      patch.label.push_back(x >= 10 && x < 50 && y >= 10 && y < 30 ? 4 : 3);
    }
  SurfaceSplitConfig config;
  config.enabled = true;
  config.normal_window_px = 2;
  const auto whole = SplitSurfaces(patch, config);
  ASSERT_TRUE(whole.ok()) << whole.status().ToString();
  // Nearly every pixel (a few noisy corner pixels join no surface).
  EXPECT_GE(whole->points.size(), 60u * 40u * 99 / 100);
  config.box_margin_m = 0.05f;
  const auto framed = SplitSurfaces(patch, config);
  ASSERT_TRUE(framed.ok()) << framed.status().ToString();
  EXPECT_FALSE(framed->fell_back);
  std::size_t front = 0, other = 0;
  for (const Point& p : framed->points) {
    const long x = std::lround(p.x() / 0.005f) + 30, y = std::lround(p.y() / 0.005f) + 20;
    (x >= 10 && x < 50 && y >= 10 && y < 30 ? front : other)++;
  }
  // The box's edge pixels lie on the shrunk bounds (rounding may take either side).
  EXPECT_GE(front, 38u * 18u);
  EXPECT_EQ(other, 0u);
  config.box_margin_m = -0.01f;
  EXPECT_FALSE(SplitSurfaces(patch, config).ok());
}

TEST(SurfaceSplitTest, RefusesUnorganizedCloudsEmptyPatchesAndBadSettings) {
  Cloud flat;
  flat.points = {Point(0, 0, 1), Point(0, 0.01f, 1)};
  flat.width = 2;
  EXPECT_EQ(SplitSurfaces(flat, {}).status().code(), StatusCode::kInvalidArgument);
  Cloud empty;
  empty.width = empty.height = 4;
  empty.points.assign(16, Point::Constant(kNaN));
  EXPECT_EQ(SplitSurfaces(empty, {}).status().code(), StatusCode::kInvalidArgument);
  SurfaceSplitConfig bad;
  bad.max_normal_angle_deg = 0;
  EXPECT_EQ(SplitSurfaces(ThreeFrontsAndFloor(), bad).status().code(),
            StatusCode::kInvalidArgument);
  bad = {};
  bad.normal_window_px = 0;
  EXPECT_FALSE(bad.Validate().ok());
}

// Drawer crops of a generated room (learn seed 1) through the virtual time-of-flight camera, box
// grown by 10 cm as the furniture evaluation crops them.
TEST(SurfaceSplitTest, DrawerCropsOfARenderedRoomAreReducedTowardsTheDrawer) {
  const auto room = GenerateFurnitureRoom({}, 1);
  ASSERT_TRUE(room.ok());
  DepthSensorConfig tof;
  tof.kind = DepthSensorKind::kTimeOfFlight;
  SurfaceSplitConfig config;
  config.enabled = true;
  SurfaceSplitConfig framed = config;
  framed.box_margin_m = 0.10f;  // the crop box prior, with the crop's own margin
  double crop_share = 0, precision = 0, recall = 0, framed_precision = 0, framed_recall = 0;
  int drawers = 0;
  for (std::uint32_t id = kWallInstance + 1; id <= room->instances.size(); ++id) {
    if (room->instances[id - 1].kind != FurnitureKind::kDrawer) continue;
    const auto pose = InstanceViews(*room, id, 1, ViewSamplingConfig{}.furniture, 7 * id);
    ASSERT_TRUE(pose.ok());
    const auto view = RenderRoomView(*room, pose->front(), tof, id);
    ASSERT_TRUE(view.ok());
    const Crop crop = CropAroundObject(*view, id, 0.10f, 1);
    std::size_t in_crop = 0;
    for (std::uint32_t label : crop.label) in_crop += label == id;
    if (in_crop < 150) continue;
    ASSERT_TRUE(crop.image.organized());
    // Labels of the kept points: the split keeps pixel order, so walk the patch alongside.
    const auto measure = [&](const SurfaceSplitConfig& c, double* precision_sum,
                             double* recall_sum) {
      const auto split = SplitSurfaces(crop.image, c);
      ASSERT_TRUE(split.ok()) << split.status().ToString();
      std::size_t kept = 0, kept_drawer = 0, k = 0;
      for (std::size_t p = 0; p < crop.image.points.size() && k < split->points.size(); ++p) {
        if (!crop.image.points[p].allFinite() || crop.image.points[p] != split->points[k]) continue;
        ++k, ++kept;
        kept_drawer += crop.image.label[p] == id;
      }
      ASSERT_EQ(kept, split->points.size());
      *precision_sum += double(kept_drawer) / double(kept);
      *recall_sum += double(kept_drawer) / double(in_crop);
    };
    measure(config, &precision, &recall);
    measure(framed, &framed_precision, &framed_recall);
    crop_share += double(in_crop) / double(crop.points.size());
    ++drawers;
  }
  ASSERT_GE(drawers, 3);
  crop_share /= drawers, precision /= drawers, recall /= drawers;
  framed_precision /= drawers, framed_recall /= drawers;
  std::printf(
      "drawers %d: crop share %.3f, split precision %.3f, recall %.3f; with the crop box prior "
      "precision %.3f, recall %.3f\n",
      drawers, crop_share, precision, recall, framed_precision, framed_recall);
  // Coplanar neighbouring fronts 6 mm apart are beyond what the camera resolves at 1.4-3 m, so
  // the gain is the floor, the wall and the neighbours' breaks: purer, with most of the drawer.
  EXPECT_GT(precision, crop_share + 0.03);
  EXPECT_GT(recall, 0.85);
  // The crop box prior takes off what runs on beyond the drawer's box (coplanar neighbours).
  EXPECT_GT(framed_precision, precision + 0.10);
  EXPECT_GT(framed_recall, 0.80);
}

}  // namespace
}  // namespace affordance::core
