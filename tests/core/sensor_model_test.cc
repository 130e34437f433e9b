// The synthetic sensor of core/eval/sensor_model.h against known geometry: hidden point removal
// on a sphere (visible = facing the viewpoint), the Kinect noise model's statistics on flat walls
// at known ranges, its missing returns at grazing incidence, and resampling.
#include "core/eval/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace affordance::core {
namespace {

// A flat square wall facing the sensor at the origin, at range z, 1 cm grid.
Points Wall(float z, float half = 0.2f) {
  Points wall;
  for (float x = -half; x <= half + 1e-5f; x += 0.01f)
    for (float y = -half; y <= half + 1e-5f; y += 0.01f) wall.emplace_back(x, y, z);
  return wall;
}

TEST(SensorModel, HiddenPointRemovalKeepsTheFaceOfASphereTowardsTheViewpoint) {
  std::mt19937 rng(5);
  std::normal_distribution<float> normal;
  Points sphere;
  for (int i = 0; i < 20000; ++i) {
    Point p(normal(rng), normal(rng), normal(rng));
    sphere.push_back(0.1f * p.normalized());
  }
  const Point viewpoint(0, 0, -1);
  const Points visible = VisibleFrom(sphere, viewpoint);
  // Truth: p faces the viewpoint, p . (v - p) > 0. Away from the rim (a band of 20 degrees on
  // either side: VisibleFrom lets surfaces inclined up to atan(3) = 72 degrees hide nothing of
  // themselves) nearly every point must be classified right.
  std::size_t truth = 0, wrong = 0;
  std::vector<char> kept(sphere.size(), 0);
  for (const Point& v : visible) {
    for (std::size_t i = 0; i < sphere.size(); ++i)
      if (sphere[i] == v) kept[i] = 1;
  }
  for (std::size_t i = 0; i < sphere.size(); ++i) {
    const Point& p = sphere[i];
    const float facing = p.normalized().dot((viewpoint - p).normalized());
    if (std::abs(facing) < std::sin(20.f * static_cast<float>(M_PI) / 180.f)) continue;
    truth += facing > 0;
    wrong += (facing > 0) != (kept[i] != 0);
  }
  EXPECT_GT(truth, 5000u);
  EXPECT_LT(double(wrong) / double(truth), 0.02);
  EXPECT_LT(visible.size(), sphere.size() * 0.6);
  EXPECT_GT(visible.size(), sphere.size() * 0.35);
}

TEST(SensorModel, KinectAxialNoiseGrowsWithRangeSquaredAsModelled) {
  const KinectNoiseModel model;
  for (const float z : {1.0f, 2.0f, 3.0f}) {
    const Points wall = Wall(z, 0.5f);
    const Points noisy = AddKinectNoise(wall, Point::Zero(), model, 11);
    ASSERT_GT(noisy.size(), wall.size() * 0.99) << "a wall facing the sensor loses no return";
    double sum = 0, sum2 = 0;
    for (const Point& p : noisy) {
      const double range_error = p.norm() - Point(p.x() * z / p.z(), p.y() * z / p.z(), z).norm();
      sum += range_error;
      sum2 += range_error * range_error;
    }
    const double n = double(noisy.size());
    const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    const double expected =
        model.sigma_a + model.sigma_b * (z - model.sigma_c) * (z - model.sigma_c);
    // Quantisation adds its own (uniform) spread: step^2 / 12.
    const double step = z * z / (model.focal_px * model.baseline_m * model.subpixel);
    const double with_steps = std::sqrt(expected * expected + step * step / 12);
    EXPECT_NEAR(sigma, with_steps, 0.2 * with_steps) << "z " << z;
    EXPECT_NEAR(sum / n, 0.0, 0.2 * with_steps) << "unbiased at z " << z;
  }
}

TEST(SensorModel, DisparityIsQuantisedToSubpixelSteps) {
  const KinectNoiseModel model;
  const float fb = model.focal_px * model.baseline_m;
  for (const float range : {0.8f, 1.3f, 2.7f}) {
    const float reported = QuantisedRange(range, model);
    const float disparity_steps = fb / reported * float(model.subpixel);
    EXPECT_NEAR(disparity_steps, std::round(disparity_steps), 1e-2f);
    EXPECT_LE(std::abs(reported - range), range * range / (fb * model.subpixel));
  }
}

TEST(SensorModel, MissingReturnsAtGrazingIncidence) {
  // A wall tilted by angle t about the x axis: its incidence from a sensor 1 m in front is ~t.
  const auto kept_share = [](float tilt_deg) {
    const float t = tilt_deg * static_cast<float>(M_PI) / 180.f;
    Points wall;
    for (float x = -0.1f; x <= 0.1f; x += 0.005f)
      for (float s = -0.1f; s <= 0.1f; s += 0.005f)
        wall.emplace_back(x, s * std::cos(t), 1.0f + s * std::sin(t));
    return double(AddKinectNoise(wall, Point::Zero(), KinectNoiseModel{}, 3).size()) /
           double(wall.size());
  };
  EXPECT_GT(kept_share(30), 0.99);
  EXPECT_NEAR(kept_share(72.5f), 0.5, 0.12);  // half-way between 60 and 85 degrees
  EXPECT_LT(kept_share(88), 0.05);
}

TEST(SensorModel, ResamplingHalvesAndDoublesTheDensity) {
  const Points wall = Wall(1.0f);
  EXPECT_NEAR(MedianSpacing(wall), 0.01f, 1e-4f);
  const Points half = Resample(wall, 0.5f, 1);
  EXPECT_NEAR(double(half.size()) / double(wall.size()), 0.5, 0.05);
  const Points doubled = Resample(wall, 2.f, 1);
  EXPECT_EQ(doubled.size(), 2 * wall.size());
  EXPECT_NEAR(MedianSpacing(doubled), 0.005f, 1e-4f);
  EXPECT_TRUE(VisibleFrom({}, Point::Zero()).empty());
  EXPECT_EQ(MedianSpacing({Point::Zero()}), 0.f);
}

}  // namespace
}  // namespace affordance::core
