// RayBulge (core/scene/ray_bulge.h) on surfaces of known shape seen from the sensor at the origin:
// a ball's visible cap bulges towards the sensor, a face across the ray does not, a bowl's inside
// bulges away. Then the containment merge's veto on a virtual Kinect frame of a ball resting in
// a bowl (core/virtual_sensor), against the frame's ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/scene/containment_merge.h"
#include "core/scene/ray_bulge.h"
#include "tests/core/virtual_table_scene.h"

namespace affordance::core::scene_internal {
namespace {

// The points of the sphere about `centre` of `radius` whose normals face the sensor (near) or
// face away from it (far: the inside of a bowl that opens towards the sensor).
Points SphereHalf(const Eigen::Vector3f& centre, float radius, bool near) {
  Points points;
  for (int i = 0; i < 120; ++i) {  // even in cos(polar) and azimuth: even over the area
    for (int j = 0; j < 120; ++j) {
      const float z = 1 - 2 * (i + 0.5f) / 120, r = std::sqrt(1 - z * z);
      const float azimuth = 2 * static_cast<float>(M_PI) * j / 120;
      const Eigen::Vector3f n(r * std::cos(azimuth), r * std::sin(azimuth), z);
      const Eigen::Vector3f p = centre + radius * n;
      if ((n.dot(p) < 0) == near) points.push_back(p);
    }
  }
  return points;
}

std::vector<std::uint32_t> All(const Points& points) {
  std::vector<std::uint32_t> all(points.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

TEST(RayBulge, ABallBulgesTowardsTheSensorAFaceDoesNotABowlsInsideBulgesAway) {
  const Eigen::Vector3f centre(0.1f, -0.05f, 0.9f);
  const Points ball = SphereHalf(centre, 0.04f, true);
  const std::optional<float> convex = RayBulge(ball, All(ball));
  ASSERT_TRUE(convex.has_value());
  // A hemisphere seen face on: its centroid R / 2 behind its apex, its lateral spread 0.82 R.
  EXPECT_NEAR(*convex, 0.59f, 0.05f);

  Points face;  // a square face across the ray through its centre
  const Eigen::Vector3f ray = centre.normalized();
  const Eigen::Vector3f u = ray.cross(Eigen::Vector3f::UnitY()).normalized(), v = ray.cross(u);
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) face.push_back(centre + 0.002f * (i * u + j * v));
  const std::optional<float> flat = RayBulge(face, All(face));
  ASSERT_TRUE(flat.has_value());
  EXPECT_NEAR(*flat, 0.0f, 0.02f);

  const Points dish = SphereHalf(centre, 0.04f, false);
  const std::optional<float> concave = RayBulge(dish, All(dish));
  ASSERT_TRUE(concave.has_value());
  EXPECT_NEAR(*concave, -0.59f, 0.05f);

  EXPECT_FALSE(RayBulge(ball, {}).has_value());
  Points ring;  // no point near the ray through its centroid: no answer
  for (int j = 0; j < 360; ++j) {
    const float a = static_cast<float>(M_PI) * j / 180;
    ring.push_back(centre + 0.05f * (std::cos(a) * u + std::sin(a) * v));
  }
  EXPECT_FALSE(RayBulge(ring, All(ring)).has_value());
}

// A ball resting in a bowl on a table, seen by the virtual Kinect from 0.6 m up and 0.55 m away.
// Without the veto the containment merge joins the ball to the bowl it lies in (it is inside the
// bowl's footprint, below its rim, with no support contact); with it both are recovered.
TEST(RayBulge, ABallRestingInABowlStaysApartFromTheBowl) {
  const TriangleMesh bowl = MakeBowl(0.17f, 0.07f, 0.004f);
  const TriangleMesh ball = MakeSphere(0.07f);
  Eigen::Isometry3f ball_pose = Eigen::Isometry3f::Identity();
  ball_pose.translation() = Eigen::Vector3f(0, 0, 0.004f);
  auto cloud =
      VirtualTableScene({{&bowl, Eigen::Isometry3f::Identity(), 2}, {&ball, ball_pose, 3}});
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  const auto score = [&](float max_bulge) {
    SceneConfig config;
    config.containment_max_bulge = max_bulge;
    return SegmentAndScore(*cloud, config);
  };
  const SegmentationMetrics with = score(SceneConfig().containment_max_bulge), without = score(0);
  ASSERT_EQ(with.gt_objects, 2);
  EXPECT_EQ(with.recovered, 2);
  EXPECT_EQ(with.over_segmented, 0);
  EXPECT_EQ(with.under_segmented, 0);
  EXPECT_GT(without.under_segmented, 0) << "the ball is joined to the bowl it rests in";
}

}  // namespace
}  // namespace affordance::core::scene_internal
