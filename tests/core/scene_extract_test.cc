// ExtractObjects on synthetic scenes whose ground truth is known by construction: a table seen
// obliquely by the sensor with two boxes on it (plus background beyond max_depth_m and NaNs).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "core/scene/scene.h"

namespace affordance::core {
namespace {

struct Synthetic {
  Cloud cloud;
  std::vector<std::set<std::uint32_t>> box_points;  // per box: all its indices
  std::vector<std::set<std::uint32_t>> box_core;    // per box: points well above the table
  std::vector<Eigen::Vector3f> box_centres;         // in the table frame, mapped to sensor
};

// Table frame: x right, y along the table away from the sensor, z up; mapped into the sensor
// frame (z forward, y down) by a 35 degree downward look from 0.8 m above the table.
Eigen::Isometry3f TableToSensor() {
  Eigen::Matrix3f table_to_level;  // table (x, y forward, z up) -> level camera (x, y down, z fwd)
  table_to_level << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const Eigen::AngleAxisf pitch(-35.0f * static_cast<float>(M_PI) / 180.0f,
                                Eigen::Vector3f::UnitX());
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() = pitch.toRotationMatrix().transpose() * table_to_level;
  t.translation() = t.linear() * Eigen::Vector3f(0, 0, -0.8f);
  return t;
}

Synthetic MakeScene(bool with_table = true) {
  Synthetic s;
  const Eigen::Isometry3f to_sensor = TableToSensor();
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  auto add = [&](const Eigen::Vector3f& table_point) {
    const Eigen::Vector3f n(noise(rng), noise(rng), noise(rng));
    s.cloud.points.push_back(to_sensor * table_point + n);
    return static_cast<std::uint32_t>(s.cloud.points.size() - 1);
  };
  const float step = 0.004f;
  if (with_table) {
    for (float x = -0.4f; x <= 0.4f; x += step) {
      for (float y = 0.3f; y <= 1.1f; y += step) add({x, y, 0});
    }
  }
  // Boxes: centre (x, y), size (sx, sy, sz); five faces (no bottom).
  const Eigen::Vector3f centres[] = {{-0.15f, 0.6f, 0}, {0.18f, 0.8f, 0}};
  const Eigen::Vector3f sizes[] = {{0.10f, 0.14f, 0.12f}, {0.16f, 0.08f, 0.07f}};
  for (int b = 0; b < 2; ++b) {
    std::set<std::uint32_t> all, core;
    const Eigen::Vector3f lo = centres[b] - 0.5f * Eigen::Vector3f(sizes[b].x(), sizes[b].y(), 0);
    const Eigen::Vector3f hi = lo + sizes[b];
    auto face = [&](int fixed_axis, float value) {
      const int a = (fixed_axis + 1) % 3, c = (fixed_axis + 2) % 3;
      for (float u = lo[a]; u <= hi[a] + 1e-6f; u += step) {
        for (float v = lo[c]; v <= hi[c] + 1e-6f; v += step) {
          Eigen::Vector3f p;
          p[fixed_axis] = value;
          p[a] = u;
          p[c] = v;
          const std::uint32_t i = add(p);
          all.insert(i);
          if (p.z() > 0.03f) core.insert(i);
        }
      }
    };
    face(0, lo.x());
    face(0, hi.x());
    face(1, lo.y());
    face(1, hi.y());
    face(2, hi.z());
    s.box_points.push_back(all);
    s.box_core.push_back(core);
    s.box_centres.push_back(to_sensor * (centres[b] + Eigen::Vector3f(0, 0, 0.5f * sizes[b].z())));
  }
  // Background wall far behind (beyond max_depth_m) and invalid points.
  for (float x = -1.5f; x <= 1.5f; x += 0.02f) {
    for (float y = -1.0f; y <= 1.0f; y += 0.02f) s.cloud.points.emplace_back(x, y, 3.0f);
  }
  for (int i = 0; i < 100; ++i) s.cloud.points.push_back(Point::Constant(NAN));
  s.cloud.width = static_cast<std::uint32_t>(s.cloud.points.size());
  s.cloud.height = 1;
  return s;
}

// Matches each object to the box sharing most points.
int BestBox(const SceneObject& object, const Synthetic& s) {
  int best = -1;
  std::size_t best_count = 0;
  for (int b = 0; b < 2; ++b) {
    std::size_t count = 0;
    for (std::uint32_t i : object.indices) count += s.box_points[b].count(i);
    if (count > best_count) {
      best_count = count;
      best = b;
    }
  }
  return best;
}

TEST(ExtractObjects, TableWithTwoBoxesGivesExactlyTheTwoBoxes) {
  const Synthetic s = MakeScene();
  auto scene = SegmentScene(s.cloud);
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  ASSERT_TRUE(scene->has_support);
  // The support normal is the table's up direction in the sensor frame.
  const Eigen::Vector3f up = TableToSensor().linear() * Eigen::Vector3f::UnitZ();
  EXPECT_GT(scene->support.normal.dot(up), 0.999f);
  ASSERT_EQ(scene->objects.size(), 2u);
  std::set<int> matched;
  for (const SceneObject& object : scene->objects) {
    const int b = BestBox(object, s);
    ASSERT_GE(b, 0);
    matched.insert(b);
    EXPECT_TRUE(std::is_sorted(object.indices.begin(), object.indices.end()));
    EXPECT_EQ(object.point_count(), object.indices.size());
    // No foreign point, and every point clearly above the table is there.
    for (std::uint32_t i : object.indices) EXPECT_TRUE(s.box_points[b].count(i)) << i;
    const std::set<std::uint32_t> got(object.indices.begin(), object.indices.end());
    for (std::uint32_t i : s.box_core[b]) EXPECT_TRUE(got.count(i)) << "missing " << i;
    // The box centre lies near the true one (the open bottom shifts it up a bit).
    EXPECT_LT((object.box.centre - s.box_centres[b]).norm(), 0.02f);
  }
  EXPECT_EQ(matched.size(), 2u);
}

TEST(ExtractObjects, WithoutAPlaneEverythingValidIsClustered) {
  const Synthetic s = MakeScene(/*with_table=*/false);
  SceneConfig config;
  config.min_plane_fraction = 0.9f;  // no plane can hold 90% of these voxels
  auto scene = SegmentScene(s.cloud, config);
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  EXPECT_FALSE(scene->has_support);
  ASSERT_EQ(scene->objects.size(), 2u);
  for (const SceneObject& object : scene->objects) {
    const int b = BestBox(object, s);
    ASSERT_GE(b, 0);
    EXPECT_EQ(object.indices.size(), s.box_points[b].size());
  }
}

TEST(ExtractObjects, SizeLimitsDropSmallAndLargeClusters) {
  const Synthetic s = MakeScene();
  const std::size_t small = std::min(s.box_points[0].size(), s.box_points[1].size());
  SceneConfig config;
  config.min_object_points = static_cast<int>(small) + 1;
  auto objects = ExtractObjects(s.cloud, config);
  ASSERT_TRUE(objects.ok());
  EXPECT_EQ(objects->size(), 1u);
  config.min_object_points = 1;
  config.max_object_points = 10;
  objects = ExtractObjects(s.cloud, config);
  ASSERT_TRUE(objects.ok());
  EXPECT_TRUE(objects->empty());
}

TEST(ExtractObjects, RejectsBadInput) {
  Cloud empty;
  EXPECT_EQ(ExtractObjects(empty).status().code(), StatusCode::kInvalidArgument);
  Cloud nan;
  nan.points.assign(10, Point::Constant(NAN));
  nan.width = 10;
  EXPECT_EQ(ExtractObjects(nan).status().code(), StatusCode::kInvalidArgument);
  Cloud organized;
  organized.points.assign(5, Point::Zero());
  organized.width = 2;
  organized.height = 3;
  EXPECT_EQ(ExtractObjects(organized).status().code(), StatusCode::kInvalidArgument);
  const Synthetic s = MakeScene();
  SceneConfig bad;
  bad.cluster_tolerance_m = 0;
  EXPECT_EQ(ExtractObjects(s.cloud, bad).status().code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.min_height_m = 0.6f;
  EXPECT_EQ(ExtractObjects(s.cloud, bad).status().code(), StatusCode::kInvalidArgument);
  bad = {};
  bad.max_object_points = 0;
  EXPECT_EQ(ExtractObjects(s.cloud, bad).status().code(), StatusCode::kInvalidArgument);
  Cloud huge;
  huge.points = {Point(0, 0, 1), Point(1e9f, 0, 1)};
  huge.width = 2;
  EXPECT_EQ(ExtractObjects(huge).status().code(), StatusCode::kResourceExhausted);
}

TEST(FitOrientedBox, RecoversARotatedBoxExactly) {
  // Corners and edges of a 0.3 x 0.2 x 0.1 box, rotated and translated.
  const Eigen::Matrix3f r =
      Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3f t(0.1f, -0.2f, 1.0f), half(0.15f, 0.10f, 0.05f);
  Points points;
  for (float a = -1; a <= 1.001f; a += 0.1f) {
    for (float b = -1; b <= 1.001f; b += 0.1f) {
      for (float c : {-1.0f, 1.0f}) {  // the six faces
        points.push_back(r * Eigen::Vector3f(a, b, c).cwiseProduct(half) + t);
        points.push_back(r * Eigen::Vector3f(a, c, b).cwiseProduct(half) + t);
        points.push_back(r * Eigen::Vector3f(c, a, b).cwiseProduct(half) + t);
      }
    }
  }
  std::vector<std::uint32_t> all(points.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  Eigen::Vector3f centroid;
  const OrientedBox box = FitOrientedBox(points, all, &centroid);
  EXPECT_LT((centroid - t).norm(), 1e-4f);
  EXPECT_LT((box.centre - t).norm(), 1e-4f);
  EXPECT_NEAR(box.extents.x(), 0.30f, 1e-4f);
  EXPECT_NEAR(box.extents.y(), 0.20f, 1e-4f);
  EXPECT_NEAR(box.extents.z(), 0.10f, 1e-4f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(std::abs(box.axes.col(c).dot(r.col(c))), 1.0f, 1e-4f);
  EXPECT_NEAR(box.axes.determinant(), 1.0f, 1e-4f);
}

}  // namespace
}  // namespace affordance::core
