// The scene and capture sections of the daemon's YAML: keys reach core::SceneConfig and
// server::CaptureConfig, the shipped config/affordanced.yaml states the built-in defaults,
// unknown keys and nonsense values are refused.
#include <gtest/gtest.h>

#include "config/config_loader.h"

namespace affordance::config {
namespace {

TEST(SceneConfig, ShippedFileStatesTheDefaults) {
  const std::string path = std::string(TEST_DATA_DIR) + "/../../config/affordanced.yaml";
  auto config = LoadDaemonConfigFile(path);
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_TRUE(ValidateDaemonConfig(*config).ok());
  const core::SceneConfig &s = config->scene, d;
  EXPECT_EQ(s.max_depth_m, d.max_depth_m);
  EXPECT_EQ(s.voxel_size_m, d.voxel_size_m);
  EXPECT_EQ(s.plane_distance_m, d.plane_distance_m);
  EXPECT_EQ(s.plane_iterations, d.plane_iterations);
  EXPECT_EQ(s.min_plane_fraction, d.min_plane_fraction);
  EXPECT_EQ(s.up_hint, d.up_hint);
  EXPECT_EQ(s.max_support_tilt_deg, d.max_support_tilt_deg);
  EXPECT_EQ(s.max_plane_candidates, d.max_plane_candidates);
  EXPECT_EQ(s.min_height_m, d.min_height_m);
  EXPECT_EQ(s.max_height_m, d.max_height_m);
  EXPECT_EQ(s.restrict_to_support_hull, d.restrict_to_support_hull);
  EXPECT_EQ(s.hull_margin_m, d.hull_margin_m);
  EXPECT_EQ(s.cluster_tolerance_m, d.cluster_tolerance_m);
  EXPECT_EQ(s.max_colour_distance, d.max_colour_distance);
  EXPECT_EQ(s.split_concave, d.split_concave);
  EXPECT_EQ(s.normal_radius_m, d.normal_radius_m);
  EXPECT_EQ(s.smooth_angle_deg, d.smooth_angle_deg);
  EXPECT_EQ(s.curvature_threshold, d.curvature_threshold);
  EXPECT_EQ(s.concave_angle_deg, d.concave_angle_deg);
  EXPECT_EQ(s.junction_strip_hops, d.junction_strip_hops);
  EXPECT_EQ(s.min_segment_voxels, d.min_segment_voxels);
  EXPECT_EQ(s.merge_occluded, d.merge_occluded);
  EXPECT_EQ(s.occluder_margin_m, d.occluder_margin_m);
  EXPECT_EQ(s.occlusion_depth_step_m, d.occlusion_depth_step_m);
  EXPECT_EQ(s.occlusion_depth_slope, d.occlusion_depth_slope);
  EXPECT_EQ(s.occlusion_max_gap_pixels, d.occlusion_max_gap_pixels);
  EXPECT_EQ(s.occlusion_min_votes, d.occlusion_min_votes);
  EXPECT_EQ(s.occlusion_max_bend_deg, d.occlusion_max_bend_deg);
  EXPECT_EQ(s.depth_edge_sigmas, d.depth_edge_sigmas);
  EXPECT_EQ(s.depth_edge_fraction, d.depth_edge_fraction);
  EXPECT_EQ(s.absorb_by_colour, d.absorb_by_colour);
  EXPECT_EQ(s.junction_colour_distance, d.junction_colour_distance);
  EXPECT_EQ(s.junction_chromaticity, d.junction_chromaticity);
  EXPECT_EQ(s.junction_colour_convex_deg, d.junction_colour_convex_deg);
  EXPECT_EQ(s.occlusion_support_tolerance_m, d.occlusion_support_tolerance_m);
  EXPECT_EQ(s.merge_contained, d.merge_contained);
  EXPECT_EQ(s.containment_fraction, d.containment_fraction);
  EXPECT_EQ(s.containment_margin_m, d.containment_margin_m);
  EXPECT_EQ(s.containment_support_tolerance_m, d.containment_support_tolerance_m);
  EXPECT_EQ(s.containment_max_bulge, d.containment_max_bulge);
  EXPECT_EQ(s.merge_rims, d.merge_rims);
  EXPECT_EQ(s.rim_min_coverage_deg, d.rim_min_coverage_deg);
  EXPECT_EQ(s.reproject_unorganized, d.reproject_unorganized);
  EXPECT_EQ(s.min_object_points, d.min_object_points);
  EXPECT_EQ(s.max_object_points, d.max_object_points);
  EXPECT_EQ(s.seed, d.seed);
  const server::CaptureConfig &c = config->capture, e;
  EXPECT_EQ(c.enabled, e.enabled);
  EXPECT_EQ(c.device_index, e.device_index);
  EXPECT_EQ(c.with_rgb, e.with_rgb);
  EXPECT_EQ(c.frames, e.frames);
  EXPECT_EQ(c.max_frames, e.max_frames);
  EXPECT_EQ(c.frame_timeout_ms, e.frame_timeout_ms);
  EXPECT_EQ(c.max_wait_ms, e.max_wait_ms);
  EXPECT_EQ(c.min_valid_fraction, e.min_valid_fraction);
  EXPECT_EQ(c.intrinsics.fx, e.intrinsics.fx);
  EXPECT_EQ(c.intrinsics.fy, e.intrinsics.fy);
  EXPECT_EQ(c.intrinsics.cx, e.intrinsics.cx);
  EXPECT_EQ(c.intrinsics.cy, e.intrinsics.cy);
}

TEST(SceneConfig, ValuesReachTheStructs) {
  auto config = ParseDaemonConfig(
      "scene:\n  max_depth_m: 1.5\n  support: {up_hint: [0, -1, 0], iterations: 50}\n"
      "  clustering: {split_concave: false, junction_colour_convex_deg: 30}\n  occlusion: {merge: "
      "false}\n"
      "  containment: {merge: false, margin_m: 0.03}\n  rim: {min_coverage_deg: 180}\n"
      "  min_object_points: 500\n"
      "capture:\n  enabled: false\n  frames: 3\n  intrinsics: {fx: 580}\n");
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_FLOAT_EQ(config->scene.max_depth_m, 1.5f);
  EXPECT_EQ(config->scene.up_hint, Eigen::Vector3f(0, -1, 0));
  EXPECT_EQ(config->scene.plane_iterations, 50);
  EXPECT_FALSE(config->scene.split_concave);
  EXPECT_FALSE(config->scene.merge_occluded);
  EXPECT_EQ(config->scene.min_object_points, 500);
  EXPECT_FALSE(config->scene.merge_contained);
  EXPECT_FLOAT_EQ(config->scene.containment_margin_m, 0.03f);
  EXPECT_FLOAT_EQ(config->scene.rim_min_coverage_deg, 180.0f);
  EXPECT_TRUE(config->scene.merge_rims);
  EXPECT_FLOAT_EQ(config->scene.junction_colour_convex_deg, 30.0f);
  EXPECT_FALSE(config->capture.enabled);
  EXPECT_EQ(config->capture.frames, 3);
  EXPECT_FLOAT_EQ(config->capture.intrinsics.fx, 580.0f);
  EXPECT_FLOAT_EQ(config->capture.intrinsics.fy, core::CameraIntrinsics().fy);
  EXPECT_TRUE(ValidateDaemonConfig(*config).ok());
}

TEST(SceneConfig, UnknownKeysAndNonsenseAreRefused) {
  for (const char* yaml :
       {"scene:\n  max_depth: 2\n", "scene:\n  support: {distance: 1}\n", "capture:\n  fps: 30\n",
        "scene:\n  rim: {coverage: 200}\n", "scene:\n  containment: {margin: 0.1}\n",
        "capture:\n  intrinsics: {f: 1}\n", "scene:\n  support: {up_hint: [0, 1]}\n"}) {
    EXPECT_FALSE(ParseDaemonConfig(yaml).ok()) << yaml;
  }
  for (const char* yaml :
       {"scene:\n  max_depth_m: 0\n", "scene:\n  clustering: {tolerance_m: -1}\n",
        "scene:\n  support: {min_height_m: 0.5, max_height_m: 0.1}\n",
        "scene:\n  min_object_points: 10\n  max_object_points: 5\n", "capture:\n  frames: 0\n",
        "scene:\n  rim: {min_coverage_deg: 400}\n", "scene:\n  containment: {fraction: 0}\n",
        "capture:\n  frames: 40\n", "capture:\n  frame_timeout_ms: 0\n",
        "capture:\n  min_valid_fraction: 1.5\n", "capture:\n  intrinsics: {fx: 0}\n",
        "capture:\n  device_index: -1\n"}) {
    auto config = ParseDaemonConfig(yaml);
    ASSERT_TRUE(config.ok()) << yaml;
    EXPECT_FALSE(ValidateDaemonConfig(*config).ok()) << yaml;
  }
}

}  // namespace
}  // namespace affordance::config
