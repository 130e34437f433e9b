// The virtual Kinect against the sensor model it implements: depth and noise of a plane at a known
// distance, the projector's shadow, grazing angles, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/capture/depth_to_cloud.h"
#include "core/virtual_sensor/kinect_model.h"
#include "core/virtual_sensor/primitive_meshes.h"
#include "core/virtual_sensor/rasterizer.h"

namespace affordance::core {
namespace {

// A 4 m x 4 m plane facing the camera (camera frame = world frame) at `distance`, tilted about
// the y axis by `tilt_deg`.
struct Wall {
  TriangleMesh mesh = MakeRectangle(4.f, 4.f);
  std::vector<PlacedMesh> Scene(float distance, float tilt_deg = 0) const {
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.translation() = Eigen::Vector3f(0, 0, distance);
    pose.rotate(Eigen::AngleAxisf(tilt_deg * float(M_PI) / 180, Eigen::Vector3f::UnitY()));
    return {{&mesh, pose, 1}};
  }
};

struct DepthStats {
  double mean = 0, stddev = 0;
  std::size_t valid = 0;
};

DepthStats Stats(const Cloud& cloud) {
  DepthStats s;
  double sum = 0, sum2 = 0;
  for (const Point& p : cloud.points) {
    if (!p.allFinite()) continue;
    sum += p.z();
    sum2 += double(p.z()) * p.z();
    ++s.valid;
  }
  s.mean = sum / s.valid;
  s.stddev = std::sqrt(sum2 / s.valid - s.mean * s.mean);
  return s;
}

Cloud Render(const std::vector<PlacedMesh>& scene, const KinectModelConfig& config,
             std::uint64_t seed = 7) {
  auto frame = SimulateKinect(scene, Eigen::Isometry3f::Identity(), config, seed);
  EXPECT_TRUE(frame.ok()) << frame.status().ToString();
  auto cloud = SimulatedCloud(*frame, config);
  EXPECT_TRUE(cloud.ok()) << cloud.status().ToString();
  return std::move(cloud).value();
}

// Expected depth standard deviation: Gaussian disparity noise of sigma a / |slope| raw units plus
// the rounding to integer disparities (variance 1/12), times the depth step of one raw unit.
double ExpectedSigma(const KinectModelConfig& config, double z) {
  const double slope = 0.0030711016;
  const double sigma_raw = config.axial_sigma_at_1m_m / slope;
  return std::sqrt(sigma_raw * sigma_raw + 1.0 / 12) * slope * z * z;
}

TEST(VirtualKinectTest, PlaneAtKnownDistanceHasTheModelsDepthAndNoise) {
  const Wall wall;
  const KinectModelConfig config;
  for (const float distance : {1.0f, 2.0f}) {
    const Cloud cloud = Render(wall.Scene(distance), config);
    ASSERT_EQ(cloud.width, 640u);
    ASSERT_EQ(cloud.height, 480u);
    const DepthStats s = Stats(cloud);
    EXPECT_EQ(s.valid, cloud.size()) << "a fronto-parallel wall returns everywhere";
    EXPECT_NEAR(s.mean, distance, 0.1 * ExpectedSigma(config, distance));
    EXPECT_NEAR(s.stddev, ExpectedSigma(config, distance), 0.05 * ExpectedSigma(config, distance))
        << "at " << distance << " m";
  }
  // sigma grows with depth^2: four times as much at 2 m as at 1 m.
  const double ratio =
      Stats(Render(wall.Scene(2.f), config)).stddev / Stats(Render(wall.Scene(1.f), config)).stddev;
  EXPECT_NEAR(ratio, 4.0, 0.2);
}

TEST(VirtualKinectTest, CorrelatedNoiseKeepsItsSigmaButVariesSmoothly) {
  const Wall wall;
  KinectModelConfig independent;
  independent.noise_correlation_px = 1;
  KinectModelConfig correlated;
  correlated.noise_correlation_px = 5;
  const Cloud a = Render(wall.Scene(1.f), independent), b = Render(wall.Scene(1.f), correlated);
  EXPECT_NEAR(Stats(a).stddev, ExpectedSigma(independent, 1.0),
              0.05 * ExpectedSigma(independent, 1.0));
  EXPECT_NEAR(Stats(b).stddev, ExpectedSigma(correlated, 1.0),
              0.05 * ExpectedSigma(correlated, 1.0));
  // Neighbouring pixels: independent noise differs by sqrt(2) sigma, correlated noise less.
  auto neighbour_rms = [](const Cloud& c) {
    double sum = 0;
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i)
      sum += std::pow(c.points[i + 1].z() - c.points[i].z(), 2);
    return std::sqrt(sum / (c.points.size() - 1));
  };
  // (Rounding to integer disparities stays independent: about 0.62 of it, not less.)
  EXPECT_LT(neighbour_rms(b), 0.7 * neighbour_rms(a));
}

TEST(VirtualKinectTest, WithoutNoiseDepthIsTheQuantisedDisparityAndPointsBackProject) {
  const Wall wall;
  KinectModelConfig config;
  config.axial_sigma_at_1m_m = 0;
  config.lateral_sigma_px = 0;
  const float distance = 1.234f;
  const Cloud cloud = Render(wall.Scene(distance), config);
  const float quantised =
      KinectDisparityToMetres(std::uint16_t(std::lround(MetresToKinectDisparity(distance))));
  EXPECT_NE(quantised, distance);
  EXPECT_NEAR(quantised, distance, 0.5 * 0.0030711016 * distance * distance);
  const CameraIntrinsics& k = config.intrinsics;
  for (const int u : {0, 100, 319, 639})
    for (const int v : {0, 240, 479}) {
      const Point& p = cloud.points[std::size_t(v) * 640 + u];
      EXPECT_FLOAT_EQ(p.z(), quantised);
      EXPECT_NEAR(p.x(), (u - k.cx) * quantised / k.fx, 1e-5);
      EXPECT_NEAR(p.y(), (v - k.cy) * quantised / k.fy, 1e-5);
    }
}

TEST(VirtualKinectTest, OutOfRangeDepthsReturnNothing) {
  const Wall wall;
  const KinectModelConfig config;
  EXPECT_EQ(Stats(Render(wall.Scene(0.3f), config)).valid, 0u);
  EXPECT_EQ(Stats(Render(wall.Scene(6.f), config)).valid, 0u);
}

TEST(VirtualKinectTest, GrazingSurfacesLoseTheirReturns) {
  const Wall wall;
  const KinectModelConfig config;
  const std::size_t facing = Stats(Render(wall.Scene(2.f, 0), config)).valid;
  // Tilted by 30 degrees, no ray meets the wall at more than 30 + 29 degrees (the half field of
  // view): all returns stay. At 60 degrees, the rays on the far side meet it beyond the fade-out
  // start. At 88 degrees none come back.
  const std::size_t oblique = Stats(Render(wall.Scene(2.f, 30), config)).valid;
  const std::size_t steep = Stats(Render(wall.Scene(2.f, 60), config)).valid;
  const std::size_t grazing = Stats(Render(wall.Scene(2.f, 88), config)).valid;
  EXPECT_EQ(facing, std::size_t{640 * 480});
  EXPECT_EQ(oblique, facing);
  EXPECT_LT(steep, facing * 95 / 100);
  EXPECT_GT(steep, facing / 2);
  EXPECT_EQ(grazing, 0u);
}

TEST(VirtualKinectTest, ProjectorCastsAShadowOfTheExpectedWidthLeftOfAnOccluder) {
  // A 10 cm box whose front face is at z1 = 0.8 m, before a wall at z2 = 1.2 m. The projector at
  // +x (baseline b) shadows a strip of f b (1/z1 - 1/z2) pixels on the wall left of the box.
  const Wall wall;
  const TriangleMesh box = MakeBox({0.1f, 0.1f, 0.1f});
  Eigen::Isometry3f box_pose = Eigen::Isometry3f::Identity();
  box_pose.translation() = Eigen::Vector3f(0, 0, 0.9f);
  box_pose.rotate(Eigen::AngleAxisf(float(M_PI), Eigen::Vector3f::UnitX()));  // top faces camera
  std::vector<PlacedMesh> scene = wall.Scene(1.2f);
  scene.push_back({&box, box_pose, 2});
  KinectModelConfig config;
  config.lateral_sigma_px = 0;
  const Cloud cloud = Render(scene, config);
  const int row = 240;
  int first_box = -1, missing_left = 0;
  for (int u = 0; u < 640; ++u) {
    const std::size_t i = std::size_t(row) * 640 + u;
    if (cloud.label[i] == 2) {
      first_box = u;
      break;
    }
    missing_left += !cloud.points[i].allFinite();
  }
  ASSERT_GT(first_box, 0);
  const double expected = config.intrinsics.fx * config.baseline_m * (1 / 0.8 - 1 / 1.2);
  EXPECT_NEAR(missing_left, expected, 2.0);
  config.baseline_m = 0;
  const Cloud unshadowed = Render(scene, config);
  EXPECT_EQ(Stats(unshadowed).valid, unshadowed.size());
}

// The reference for the row-scan shadow: a z-buffer render from the projector's own pose; a
// camera pixel is lit (0) when the projector sees its point (at the 2x2 projector pixels around
// it, within a depth tolerance), shadowed (1), or not judged (-1) when its point falls outside
// the projector's image (what lies beyond is not rendered).
std::vector<int> ShadowFromProjectorRender(const std::vector<PlacedMesh>& scene,
                                           const KinectModelConfig& config) {
  DepthRender camera, projector;
  Rasterize(scene, Eigen::Isometry3f::Identity(), config.intrinsics, config.size, &camera);
  Eigen::Isometry3f projector_from_camera = Eigen::Isometry3f::Identity();
  projector_from_camera.translation() = Eigen::Vector3f(-config.baseline_m, 0, 0);
  Rasterize(scene, projector_from_camera, config.intrinsics, config.size, &projector);
  const CameraIntrinsics& k = config.intrinsics;
  const int w = config.size.width, h = config.size.height;
  std::vector<int> shadow(camera.depth.size(), 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = camera.depth[std::size_t(v) * w + u];
      if (!std::isfinite(z)) continue;
      const float pu = ((u - k.cx) * z / k.fx - config.baseline_m) * k.fx / z + k.cx;
      const int u0 = static_cast<int>(std::floor(pu));
      if (u0 < 0 || u0 + 1 >= w) {
        shadow[std::size_t(v) * w + u] = -1;
        continue;
      }
      bool lit = false;
      for (int dv = 0; dv <= 1 && !lit; ++dv)
        for (int du = 0; du <= 1 && !lit; ++du) {
          const int vv = std::min(v + dv, h - 1);
          lit = projector.depth[std::size_t(vv) * w + u0 + du] >= z - (0.005f + 0.01f * z);
        }
      shadow[std::size_t(v) * w + u] = lit ? 0 : 1;
    }
  return shadow;
}

TEST(VirtualKinectTest, RowScanShadowAgreesWithARenderFromTheProjector) {
  // A wall with boxes at several depths, one turned so that its faces slant to the projector.
  const Wall wall;
  const TriangleMesh box = MakeBox({0.2f, 0.15f, 0.25f});
  std::vector<PlacedMesh> scene = wall.Scene(2.0f);
  const float placements[4][4] = {{-0.3f, -0.1f, 0.9f, 0.f},
                                  {0.25f, 0.1f, 1.3f, 0.6f},
                                  {0.f, 0.3f, 1.6f, 1.1f},
                                  {0.5f, -0.3f, 1.1f, 0.3f}};
  for (const auto& p : placements) {
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.translation() = Eigen::Vector3f(p[0], p[1], p[2]);
    pose.rotate(Eigen::AngleAxisf(p[3], Eigen::Vector3f::UnitY()));
    pose.rotate(Eigen::AngleAxisf(float(M_PI) / 2, Eigen::Vector3f::UnitX()));
    scene.push_back({&box, pose, 2});
  }
  KinectModelConfig config;
  config.axial_sigma_at_1m_m = 0;
  config.lateral_sigma_px = 0;
  config.grazing_start_deg = config.grazing_end_deg = 90;
  const Cloud cloud = Render(scene, config);
  // Faces turned away from the projector get no light in the scan; the reference's depth
  // tolerance lights their first few millimetres: they differ on a few pixel columns at box edges.
  auto compare = [](const Cloud& rendered, const std::vector<int>& reference) {
    std::size_t judged = 0, agree = 0, shadowed = 0, reference_shadowed = 0;
    for (std::size_t i = 0; i < rendered.size(); ++i) {
      if (reference[i] < 0) continue;
      const bool missing = !rendered.points[i].allFinite();
      ++judged;
      agree += missing == (reference[i] == 1);
      shadowed += missing;
      reference_shadowed += reference[i];
    }
    EXPECT_GT(judged, rendered.size() * 9 / 10);
    EXPECT_GT(reference_shadowed, 3000u) << "the boxes cast shadows";
    EXPECT_NEAR(double(shadowed), double(reference_shadowed), 0.2 * reference_shadowed);
    EXPECT_GT(double(agree) / judged, 0.995);
  };
  compare(Render(scene, config), ShadowFromProjectorRender(scene, config));
  // A projector on the other side shadows the other side.
  config.baseline_m = -0.075f;
  compare(Render(scene, config), ShadowFromProjectorRender(scene, config));
}

TEST(VirtualKinectTest, SameSeedSameFrameOtherSeedOtherNoise) {
  const Wall wall;
  const KinectModelConfig config;
  auto a = SimulateKinect(wall.Scene(1.5f), Eigen::Isometry3f::Identity(), config, 11);
  auto b = SimulateKinect(wall.Scene(1.5f), Eigen::Isometry3f::Identity(), config, 11);
  auto c = SimulateKinect(wall.Scene(1.5f), Eigen::Isometry3f::Identity(), config, 12);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->frame.depth, b->frame.depth);
  EXPECT_EQ(a->id, b->id);
  EXPECT_NE(a->frame.depth, c->frame.depth);
}

TEST(VirtualKinectTest, ReusedBuffersGiveTheFreshFrameAndTheObjectsPoints) {
  // A box on a wall: two ids, depth edges (blur), a shadow; then the wall alone, nearer and
  // tilted (another extent of readings and of noise field), then the first scene again.
  const Wall wall;
  const TriangleMesh box = MakeBox({0.3f, 0.2f, 0.2f});
  std::vector<PlacedMesh> scene = wall.Scene(1.8f);
  Eigen::Isometry3f box_pose = Eigen::Isometry3f::Identity();
  box_pose.translation() = Eigen::Vector3f(0.1f, 0, 1.2f);
  box_pose.rotate(Eigen::AngleAxisf(0.5f, Eigen::Vector3f(1, 1, 0).normalized()));
  scene.push_back({&box, box_pose, 2});
  const KinectModelConfig config;
  const Eigen::Isometry3f camera = Eigen::Isometry3f::Identity();
  auto fresh = SimulateKinect(scene, camera, config, 5);
  ASSERT_TRUE(fresh.ok());
  VirtualKinect kinect(config);
  SimulatedFrame frame;
  ASSERT_TRUE(kinect.Simulate(scene, camera, 5, &frame).ok());
  EXPECT_EQ(frame.frame.depth, fresh->frame.depth);
  ASSERT_TRUE(kinect.Simulate(wall.Scene(0.9f, 30), camera, 6, &frame).ok());
  EXPECT_NE(frame.frame.depth, fresh->frame.depth);
  ASSERT_TRUE(kinect.Simulate(scene, camera, 5, &frame).ok());
  EXPECT_EQ(frame.frame.depth, fresh->frame.depth);
  EXPECT_EQ(frame.id, fresh->id);
  EXPECT_EQ(frame.frame.width, fresh->frame.width);
  EXPECT_EQ(frame.frame.encoding, fresh->frame.encoding);

  // The box's points: exactly the organized cloud's points labelled 2, in pixel order.
  auto box_points = [&](const SimulatedFrame& simulated) {
    Points labelled;
    auto cloud = SimulatedCloud(simulated, config);
    EXPECT_TRUE(cloud.ok());
    for (std::size_t i = 0; cloud.ok() && i < cloud->points.size(); ++i)
      if (cloud->label[i] == 2 && cloud->points[i].allFinite())
        labelled.push_back(cloud->points[i]);
    return labelled;
  };
  const Points expected = box_points(*fresh);
  ASSERT_GT(expected.size(), 1000u);
  Points points{Point::Zero()};  // cleared first
  ASSERT_TRUE(SimulatedMeshPoints(frame, config, 2, &points).ok());
  EXPECT_EQ(points, expected);

  // The box alone after the wall filled the frame: the readings, the noise field and the buffers
  // reset shrink to the box's neighbourhood, and nothing of the wall's view may leak in.
  const std::vector<PlacedMesh> alone{{&box, box_pose, 2}};
  ASSERT_TRUE(kinect.Simulate(wall.Scene(0.9f, 30), camera, 6, &frame).ok());
  ASSERT_TRUE(kinect.Simulate(alone, camera, 7, &frame).ok());
  auto fresh_alone = SimulateKinect(alone, camera, config, 7);
  ASSERT_TRUE(fresh_alone.ok());
  EXPECT_EQ(frame.frame.depth, fresh_alone->frame.depth);
  EXPECT_EQ(frame.id, fresh_alone->id);
  EXPECT_LT(frame.end_row - frame.first_row, frame.frame.height / 2);
  ASSERT_TRUE(SimulatedMeshPoints(frame, config, 2, &points).ok());
  EXPECT_EQ(points, box_points(*fresh_alone));
  EXPECT_GT(points.size(), 1000u);
  SimulatedFrame broken = frame;
  broken.id.pop_back();
  EXPECT_EQ(SimulatedMeshPoints(broken, config, 2, &points).code(), StatusCode::kInvalidArgument);
}

TEST(VirtualKinectTest, ConfigurationIsValidated) {
  EXPECT_TRUE(KinectModelConfig{}.Validate().ok());
  auto invalid = [](auto change) {
    KinectModelConfig c;
    change(c);
    return c.Validate().code() == StatusCode::kInvalidArgument;
  };
  EXPECT_TRUE(invalid([](KinectModelConfig& c) { c.intrinsics.fx = 0; }));
  EXPECT_TRUE(invalid([](KinectModelConfig& c) { c.size.width = 0; }));
  EXPECT_TRUE(invalid([](KinectModelConfig& c) { c.axial_sigma_at_1m_m = -1; }));
  EXPECT_TRUE(invalid([](KinectModelConfig& c) { c.axial_sigma_at_1m_m = NAN; }));
  EXPECT_TRUE(invalid([](KinectModelConfig& c) { c.lateral_sigma_px = 9; }));
  EXPECT_TRUE(invalid([](KinectModelConfig& c) { c.noise_correlation_px = 0; }));
  EXPECT_TRUE(
      invalid([](KinectModelConfig& c) { c.grazing_start_deg = 89, c.grazing_end_deg = 80; }));
  EXPECT_TRUE(invalid([](KinectModelConfig& c) { c.min_depth_m = 3, c.max_depth_m = 2; }));
  EXPECT_TRUE(invalid([](KinectModelConfig& c) { c.max_depth_m = 12; }));
  const Wall wall;
  KinectModelConfig bad;
  bad.baseline_m = 2;
  EXPECT_FALSE(SimulateKinect(wall.Scene(1), Eigen::Isometry3f::Identity(), bad, 1).ok());
  EXPECT_FALSE(SimulateKinect({PlacedMesh{}}, Eigen::Isometry3f::Identity(), {}, 1).ok());
}

}  // namespace
}  // namespace affordance::core
