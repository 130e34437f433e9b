#pragma once
// Synthetic sensing of a taught cloud, for asking the learner with views it never saw (all
// SYNTHETIC: the points stay real, which of them are seen and how they are disturbed is modelled).
//  - VisibleFrom: hidden point removal from a viewpoint, by a z-buffer whose pixels are sized from
//    the cloud's own point spacing (each point splats onto its pixel's neighbourhood; a point is
//    hidden when something in its neighbourhood is clearly nearer along the ray).
//  - AddKinectNoise: the Kinect v1 error model of Khoshelham & Elberink (2012) and Nguyen et al.
//    (2012): axial noise growing with the square of the range, disparity quantised to 1/8 pixel
//    (range steps growing with range^2), and missing returns at grazing incidence.
//  - Resample: half density (a random half) or double density (a midpoint towards each point's
//    nearest neighbour added).
#include <cstdint>

#include "core/cloud.h"

namespace affordance::core {

// Median distance from a point to its nearest neighbour (0 for fewer than 2 points).
float MedianSpacing(const Points& points);

// The points of `points` seen from `viewpoint` (in input order). A point is hidden by another
// within the angle of splat_pixels point spacings (seen from the median range) that is nearer by
// more than depth_tolerance_m (surfaces are noisy) plus max_slope times their distance across
// the ray (the rise of a surface inclined up to atan(max_slope), which hides nothing of itself).
Points VisibleFrom(const Points& points, const Point& viewpoint, float splat_pixels = 3.0f,
                   float depth_tolerance_m = 0.005f, float max_slope = 3.0f);

struct KinectNoiseModel {
  // Axial standard deviation a + b * (range - c)^2 (Nguyen et al. 2012, metres).
  float sigma_a = 0.0012f, sigma_b = 0.0019f, sigma_c = 0.4f;
  // Disparity: focal length (pixels) times baseline (m), quantised to 1/subpixel of a pixel.
  float focal_px = 580.f, baseline_m = 0.075f;
  int subpixel = 8;
  // Missing returns: none below min_drop_deg incidence, all above max_drop_deg, linear between.
  float min_drop_deg = 60.f, max_drop_deg = 85.f;
};

// Disturbs `points` as the sensor at `viewpoint` would see them (range along each point's ray).
// Incidence angles from each point's PCA normal (10 neighbours). Deterministic for a seed.
Points AddKinectNoise(const Points& points, const Point& viewpoint, const KinectNoiseModel& model,
                      std::uint32_t seed);
// The range the sensor reports for a true range (quantisation alone, no noise).
float QuantisedRange(float range_m, const KinectNoiseModel& model);

// factor 0.5: a random half; 2: every point plus the midpoint to its nearest neighbour.
Points Resample(const Points& points, float factor, std::uint32_t seed);

}  // namespace affordance::core
