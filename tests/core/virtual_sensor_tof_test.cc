// The virtual time-of-flight camera against the model it implements: a plane at a known distance
// reads that depth with sigma = a + b z and no quantisation steps, random dropouts at their rate,
// flying pixels only across a depth edge, the configured resolution; the sensor choice dispatches
// and validates.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "core/virtual_sensor/depth_sensor.h"
#include "core/virtual_sensor/primitive_meshes.h"

namespace affordance::core {
namespace {

// Camera frame = world frame; a 6 m square plane facing the camera at `distance`.
std::vector<PlacedMesh> PlaneAt(const TriangleMesh& plane, float distance) {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.translation() = Eigen::Vector3f(0, 0, distance);
  return {{&plane, pose, 1}};
}

Cloud Sense(const std::vector<PlacedMesh>& scene, const DepthSensorConfig& sensor) {
  auto cloud = SimulateSensorCloud(scene, Eigen::Isometry3f::Identity(), sensor, 3);
  EXPECT_TRUE(cloud.ok()) << cloud.status().ToString();
  return std::move(cloud).value();
}

TEST(TofModelTest, PlaneDepthNoiseGrowsLinearlyWithoutQuantisationSteps) {
  const TriangleMesh plane = MakeRectangle(6.f, 6.f);
  DepthSensorConfig tof;
  tof.kind = DepthSensorKind::kTimeOfFlight;
  DepthSensorConfig kinect;
  for (const float z : {1.0f, 2.0f, 3.0f}) {
    const Cloud cloud = Sense(PlaneAt(plane, z), tof);
    ASSERT_EQ(cloud.width, 512u);
    ASSERT_EQ(cloud.height, 424u);
    double sum = 0, sum2 = 0;
    std::size_t valid = 0;
    std::set<float> depths;
    for (const Point& p : cloud.points) {
      if (!p.allFinite()) continue;
      sum += p.z();
      sum2 += double(p.z()) * p.z();
      depths.insert(p.z());
      ++valid;
    }
    const double mean = sum / valid, sigma = std::sqrt(sum2 / valid - mean * mean);
    const double expected = tof.tof.sigma_base_m + tof.tof.sigma_per_metre * z;
    EXPECT_NEAR(mean, z, 0.0005);
    EXPECT_NEAR(sigma, expected, 0.1 * expected);
    // Every pixel sees the plane head-on: only the random dropouts are missing.
    const double missing = 1.0 - double(valid) / cloud.size();
    EXPECT_NEAR(missing, tof.tof.dropout, 0.004);
    // Millimetre steps: about 2.5 sigma / 1 mm distinct readings per sigma either side; the
    // Kinect's disparity steps (~2.8 cm at 3 m) leave a handful.
    EXPECT_GT(depths.size(), static_cast<std::size_t>(4000 * expected));
    const Cloud structured = Sense(PlaneAt(plane, z), kinect);
    std::set<float> kinect_depths;
    for (const Point& p : structured.points)
      if (p.allFinite()) kinect_depths.insert(p.z());
    EXPECT_LT(kinect_depths.size(), depths.size() / 2) << z;
  }
}

TEST(TofModelTest, FlyingPixelsLieBetweenSurfacesOnlyAtADepthEdge) {
  const TriangleMesh wall = MakeRectangle(8.f, 8.f), board = MakeRectangle(0.6f, 0.6f);
  Eigen::Isometry3f near_pose = Eigen::Isometry3f::Identity();
  near_pose.translation() = Eigen::Vector3f(0, 0, 1.5f);
  std::vector<PlacedMesh> scene = PlaneAt(wall, 3.0f);
  scene.push_back({&board, near_pose, 2});
  DepthSensorConfig tof;
  tof.kind = DepthSensorKind::kTimeOfFlight;
  tof.tof.sigma_base_m = 0;
  tof.tof.sigma_per_metre = 0;
  const Cloud with = Sense(scene, tof);
  tof.tof.flying_probability = 0;
  const Cloud without = Sense(scene, tof);
  auto between = [](const Cloud& c) {
    int n = 0;
    for (const Point& p : c.points)
      if (p.allFinite() && p.z() > 1.52f && p.z() < 2.98f) ++n;
    return n;
  };
  // The board's rim is ~4 x 146 pixels at 1.5 m; about half of its edge pixels fly.
  EXPECT_GT(between(with), 100);
  EXPECT_LT(between(with), 600);
  EXPECT_EQ(between(without), 0);
}

TEST(TofModelTest, ValidateRejectsOutOfRangeSettingsAndTheChoiceDispatches) {
  DepthSensorConfig config;
  config.kind = DepthSensorKind::kTimeOfFlight;
  EXPECT_TRUE(config.Validate().ok());
  config.tof.dropout = 1.0f;
  EXPECT_EQ(config.Validate().code(), StatusCode::kInvalidArgument);
  config.tof = {};
  config.tof.grazing_start_deg = 89;
  config.tof.grazing_end_deg = 80;
  EXPECT_FALSE(config.Validate().ok());
  config.tof = {};
  config.tof.max_depth_m = 70;
  EXPECT_FALSE(config.Validate().ok());
  // The Kinect's settings are not the ToF's: a bad Kinect config only matters when chosen.
  config.tof = {};
  config.kinect.noise_correlation_px = 0;
  EXPECT_TRUE(config.Validate().ok());
  config.kind = DepthSensorKind::kKinectV1;
  EXPECT_FALSE(config.Validate().ok());
  EXPECT_EQ(ParseDepthSensorKind("tof"), DepthSensorKind::kTimeOfFlight);
  EXPECT_EQ(ParseDepthSensorKind(DepthSensorKindName(DepthSensorKind::kKinectV1)),
            DepthSensorKind::kKinectV1);
  EXPECT_FALSE(ParseDepthSensorKind("lidar").has_value());
  const TriangleMesh plane = MakeRectangle(2.f, 2.f);
  std::vector<PlacedMesh> scene = PlaneAt(plane, 2.f);
  scene.push_back({nullptr, Eigen::Isometry3f::Identity(), 2});
  DepthSensorConfig tof;
  tof.kind = DepthSensorKind::kTimeOfFlight;
  EXPECT_FALSE(SimulateSensorCloud(scene, Eigen::Isometry3f::Identity(), tof, 1).ok());
}

}  // namespace
}  // namespace affordance::core
