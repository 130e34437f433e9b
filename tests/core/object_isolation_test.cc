// Object isolation on synthetic crops of known make-up: a box standing on a table, with a wall
// behind it and a neighbour's bit in the corner. Every point's origin is known from where it was
// generated, so what isolation keeps is checked point by point.
#include "core/pipeline/object_isolation.h"

#include <gtest/gtest.h>

#include <random>

#include "core/pipeline/crop_border.h"
#include "core/pipeline/pipeline.h"

namespace affordance::core {
namespace {

constexpr float kStep = 0.01f;  // the pipeline's 1 cm voxels
// The box: x in [-0.05, 0.05], y in [-0.04, 0.04], z in [0, 0.12]; seen from -y and above.
constexpr float kBoxX = 0.05f, kBoxY = 0.04f, kBoxZ = 0.12f;

struct Scene {
  Points points;
  std::vector<char> is_box;
  void Add(const Point& p, bool box, std::mt19937& rng) {
    std::normal_distribution<float> noise(0.f, 0.001f);
    points.push_back(p + Point(noise(rng), noise(rng), noise(rng)));
    is_box.push_back(box);
  }
};

void AddBox(Scene* s, std::mt19937& rng) {
  for (float x = -kBoxX; x <= kBoxX + 1e-4f; x += kStep) {
    for (float y = -kBoxY; y <= kBoxY + 1e-4f; y += kStep) s->Add({x, y, kBoxZ}, true, rng);
    for (float z = 0.02f; z < kBoxZ; z += kStep) s->Add({x, -kBoxY, z}, true, rng);  // front
  }
  for (float y = -kBoxY + kStep; y <= kBoxY + 1e-4f; y += kStep)
    for (float z = 0.02f; z < kBoxZ; z += kStep) s->Add({kBoxX, y, z}, true, rng);  // side
}

// The table z = 0 over the crop, where the box does not cover it.
void AddTable(Scene* s, float half, std::mt19937& rng) {
  for (float x = -half; x <= half + 1e-4f; x += kStep)
    for (float y = -half; y <= half + 1e-4f; y += kStep)
      if (std::abs(x) > kBoxX + 0.005f || std::abs(y) > kBoxY + 0.005f)
        s->Add({x, y, 0}, false, rng);
}

// The table z = 0 in front of the box and to its right only: a table seen from one side, which
// surrounds the box's footprint on 2 sides.
void AddTableInFrontAndRight(Scene* s, std::mt19937& rng) {
  for (float x = -0.03f; x <= 0.10f + 1e-4f; x += kStep)
    for (float y = -0.10f; y <= -0.05f + 1e-4f; y += kStep) s->Add({x, y, 0}, false, rng);
  for (float x = 0.06f; x <= 0.10f + 1e-4f; x += kStep)
    for (float y = -0.04f; y <= 0.02f + 1e-4f; y += kStep) s->Add({x, y, 0}, false, rng);
}

StatusOr<IsolatedObject> Isolate(const Scene& s, const IsolationConfig& config = {}) {
  return IsolateObject(s.points, config);
}

// Kept points that are the box's, and the share of the box's points kept.
std::pair<double, double> PrecisionRecall(const Scene& s, const Points& kept) {
  std::size_t box_kept = 0, box_all = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) box_all += s.is_box[i];
  for (const Point& p : kept) {
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (s.points[i] == p) {
        box_kept += s.is_box[i];
        break;
      }
    }
  }
  return {double(box_kept) / double(kept.size()), double(box_kept) / double(box_all)};
}

TEST(ObjectIsolation, ACleanCutOutStaysWhole) {
  std::mt19937 rng(1);
  Scene box;
  AddBox(&box, rng);
  auto result = Isolate(box);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->points.size(), box.points.size());
  EXPECT_EQ(result->planes_removed, 0);
  EXPECT_FALSE(result->fell_back);
}

TEST(ObjectIsolation, RemovesTheTableAndANeighboursBit) {
  std::mt19937 rng(2);
  Scene s;
  AddBox(&s, rng);
  AddTable(&s, 0.10f, rng);
  for (float x = 0.08f; x <= 0.10f + 1e-4f; x += kStep)  // a neighbour's corner, standing apart
    for (float z = 0.02f; z <= 0.06f + 1e-4f; z += kStep) s.Add({x, 0.09f, z}, false, rng);
  for (int i = 0; i < 30; ++i) s.Add({0.01f * (i % 10) - 0.05f, -0.10f, -0.05f}, false, rng);
  auto result = Isolate(s);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->planes_removed, 1);
  const auto [precision, recall] = PrecisionRecall(s, result->points);
  EXPECT_GE(precision, 0.99);
  EXPECT_GE(recall, 0.95);
  EXPECT_EQ(result->input_points, s.points.size());
}

// The box with a 4 cm slit at |x| < 0.015 (an occluder in front cut it in two pieces, each its own
// 2 cm cluster), on the table, with a neighbour's face that the crop's border (x = 0.10) cuts.
TEST(ObjectIsolation, KeepsThePiecesOfAnObjectTheBorderDoesNotCut) {
  std::mt19937 rng(5);
  Scene box;
  AddBox(&box, rng);
  Scene s;
  for (std::size_t i = 0; i < box.points.size(); ++i)
    if (std::abs(box.points[i].x()) > 0.015f) s.Add(box.points[i], true, rng);
  AddTable(&s, 0.10f, rng);
  for (float x = 0.08f; x <= 0.10f + 1e-4f; x += kStep)
    for (float z = 0.02f; z <= 0.10f + 1e-4f; z += kStep) s.Add({x, 0.07f, z}, false, rng);

  auto pieces = Isolate(s);
  ASSERT_TRUE(pieces.ok()) << pieces.status().ToString();
  EXPECT_EQ(pieces->planes_removed, 1);
  const auto [precision, recall] = PrecisionRecall(s, pieces->points);
  EXPECT_GE(precision, 0.99);
  EXPECT_GE(recall, 0.95);

  IsolationConfig one_cluster;
  one_cluster.keep_interior = false;
  auto largest = Isolate(s, one_cluster);
  ASSERT_TRUE(largest.ok());
  const auto [largest_precision, largest_recall] = PrecisionRecall(s, largest->points);
  EXPECT_GE(largest_precision, 0.99);
  EXPECT_LT(largest_recall, 0.7);  // one piece of the two
}

// A table seen from one side: it surrounds the box's footprint on 2 sides only (in front and to
// the right), and the box lies inside the crop's border there.
TEST(ObjectIsolation, RemovesATableSeenFromOneSide) {
  std::mt19937 rng(6);
  Scene s;
  AddBox(&s, rng);
  AddTableInFrontAndRight(&s, rng);
  IsolationConfig two_sides;
  two_sides.interior_surround_sides = 2;
  two_sides.sensor_side_surround_sides = 0;  // no sensor: the origin is inside the box
  auto result = Isolate(s, two_sides);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->planes_removed, 1);
  const auto [precision, recall] = PrecisionRecall(s, result->points);
  EXPECT_GE(precision, 0.99);
  EXPECT_GE(recall, 0.95);

  IsolationConfig three_sides;
  three_sides.sensor_side_surround_sides = 0;
  auto kept = Isolate(s, three_sides);  // 3 sides
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->planes_removed, 0);
}

// The same table seen from one side, in the frame of a sensor above, in front and to the right of
// it (the sensor at the origin; it sees the box's top, front and right faces): the box lies between
// the table and the sensor, so 2 sides are enough (sensor_side_surround_sides: 2). Seen
// from below the table, the box would lie behind the plane, as the rest of an object lies behind
// its faces, and the plane stays.
TEST(ObjectIsolation, RemovesATableTheObjectStandsOnTowardsTheSensor) {
  std::mt19937 rng(6);
  Scene s;
  AddBox(&s, rng);
  AddTableInFrontAndRight(&s, rng);
  const auto seen_from = [&](const Point& sensor) {
    Scene moved = s;
    for (Point& p : moved.points) p -= sensor;
    return moved;
  };
  IsolationConfig sensor_side;
  sensor_side.sensor_side_surround_sides = 2;
  const Scene above = seen_from(Point(0.3f, -0.6f, 0.5f));
  auto result = Isolate(above, sensor_side);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->planes_removed, 1);
  const auto [precision, recall] = PrecisionRecall(above, result->points);
  EXPECT_GE(precision, 0.99);
  EXPECT_GE(recall, 0.95);

  IsolationConfig three_sides;
  three_sides.sensor_side_surround_sides = 0;
  auto kept = Isolate(above, three_sides);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->planes_removed, 0);

  auto below = Isolate(seen_from(Point(0.3f, -0.6f, -0.5f)), sensor_side);
  ASSERT_TRUE(below.ok());
  EXPECT_EQ(below->planes_removed, 0);
}

// A clean cut-out in its sensor's frame keeps its faces: the box lies behind each of them.
TEST(ObjectIsolation, ACleanCutOutSeenByItsSensorStaysWhole) {
  std::mt19937 rng(7);
  Scene box;
  AddBox(&box, rng);
  for (Point& p : box.points) p -= Point(0.3f, -0.6f, 0.5f);
  IsolationConfig sensor_side;
  sensor_side.sensor_side_surround_sides = 2;
  auto result = Isolate(box, sensor_side);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->points.size(), box.points.size());
  EXPECT_EQ(result->planes_removed, 0);
}

// Faces and pieces on a known layout: the border cuts what reaches a face the background reaches.
TEST(CropBorder, PiecesInsideTheBoxAreKeptAndCutOnesDropped) {
  Points points;
  std::vector<std::uint32_t> background, rest;
  for (int i = 0; i <= 10; ++i) {  // the floor of the box, z = 0, x and y in [0, 1]
    for (int j = 0; j <= 10; ++j) {
      background.push_back(static_cast<std::uint32_t>(points.size()));
      points.emplace_back(0.1f * i, 0.1f * j, 0.f);
    }
  }
  for (int k = 1; k <= 5; ++k) {  // a column in the middle, reaching the top face z = 0.5
    rest.push_back(static_cast<std::uint32_t>(points.size()));
    points.emplace_back(0.5f, 0.5f, 0.1f * k);
  }
  for (int k = 1; k <= 3; ++k) {  // a column on the x = 1 face
    rest.push_back(static_cast<std::uint32_t>(points.size()));
    points.emplace_back(1.f, 0.2f, 0.1f * k);
  }
  const CropBounds box = BoundsOf(points);
  EXPECT_EQ(box.hi, Point(1.f, 1.f, 0.5f));
  const std::uint8_t cut = FacesReached(points, background, box, 0.01f);
  EXPECT_EQ(cut, 0b011111);  // every face but z high
  const auto inside = InteriorPieces(points, rest, box, cut, 0.01f, 0.15f, 0.f);
  EXPECT_EQ(inside, std::vector<std::uint32_t>(rest.begin(), rest.begin() + 5));
  EXPECT_TRUE(InteriorPieces(points, rest, box, 0, 0.01f, 0.15f, 0.f).empty());
}

TEST(ObjectIsolation, RemovesAWallBehindWhenAllowedTwoPlanes) {
  std::mt19937 rng(3);
  Scene s;
  AddBox(&s, rng);
  AddTable(&s, 0.10f, rng);
  for (float x = -0.10f; x <= 0.10f + 1e-4f; x += kStep)  // wall y = 0.10, above the table
    for (float z = 0.01f; z <= 0.25f + 1e-4f; z += kStep) s.Add({x, 0.10f, z}, false, rng);
  IsolationConfig config;
  config.max_background_planes = 2;
  auto result = Isolate(s, config);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->planes_removed, 2);
  const auto [precision, recall] = PrecisionRecall(s, result->points);
  EXPECT_GE(precision, 0.99);
  EXPECT_GE(recall, 0.9);
}

TEST(ObjectIsolation, DisabledOrFailingKeepsTheWholeCloud) {
  std::mt19937 rng(4);
  Scene s;
  AddBox(&s, rng);
  AddTable(&s, 0.10f, rng);
  IsolationConfig config;
  config.min_object_points = s.points.size() + 1;  // nothing could be enough
  auto result = Isolate(s, config);
  ASSERT_TRUE(result.ok());
  EXPECT_TRUE(result->fell_back);
  EXPECT_EQ(result->points.size(), s.points.size());

  Cloud cloud;
  cloud.points = s.points;
  cloud.width = static_cast<std::uint32_t>(s.points.size());
  PipelineConfig on, off;
  on.preprocess.voxel_leaf_m = off.preprocess.voxel_leaf_m = 0;
  off.isolation.enabled = false;
  auto whole = Describe(cloud, off);
  auto object = Describe(cloud, on);
  ASSERT_TRUE(whole.ok() && object.ok());
  EXPECT_EQ(whole->cloud.size(), s.points.size());
  EXPECT_LT(object->cloud.size(), whole->cloud.size());
}

TEST(ObjectIsolation, RefusesBadConfigsAndEmptyInput) {
  EXPECT_TRUE(IsolationConfig{}.Validate().ok());
  const auto invalid = [](auto set) {
    IsolationConfig c;
    set(c);
    return c.Validate().code() == StatusCode::kInvalidArgument;
  };
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.plane_distance_m = 0; }));
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.min_plane_fraction = 0; }));
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.min_surround_sides = 5; }));
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.footprint_quantile = 0.5f; }));
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.cluster_tolerance_m = -1; }));
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.border_margin_m = -0.01f; }));
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.interior_surround_sides = 5; }));
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.sensor_side_surround_sides = -1; }));
  EXPECT_TRUE(invalid([](IsolationConfig& c) { c.max_background_planes = -1; }));
  IsolationConfig named;
  named.surround_margin_m = -1;
  EXPECT_EQ(named.Validate().message().rfind("isolation.surround_margin_m:", 0), 0u);
  EXPECT_EQ(IsolateObject({}, IsolationConfig{}).status().code(), StatusCode::kInvalidArgument);
  IsolationConfig bad;
  bad.plane_iterations = 0;
  EXPECT_EQ(IsolateObject({Point::Zero()}, bad).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace affordance::core
