// One validation story: every part of the daemon's configuration validates itself, and
// config::ValidateDaemonConfig composes exactly those checks. Each bad field is refused with the
// key it has in the shipped config/affordanced.yaml (checked against that file with yaml-cpp).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "config/config_loader.h"
#include "core/learning/learner_config_check.h"

namespace affordance::config {
namespace {

const std::string kShipped = std::string(PROJECT_SOURCE_DIR) + "/config/affordanced.yaml";

// Whether the dotted key path exists in the shipped file.
bool ShippedFileHasKey(const std::string& path) {
  YAML::Node node = YAML::LoadFile(kShipped);
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node.IsMap() || !node[part]) return false;
    node = node[part];
  }
  return true;
}

struct BadField {
  std::string key;  // as the message must name it
  std::function<void(server::DaemonConfig&)> spoil;
  // The part's own check: it alone must give the composed message.
  std::function<core::Status(const server::DaemonConfig&)> part;
};

std::vector<BadField> BadFields() {
  using C = server::DaemonConfig;
  const auto pipeline = [](const C& c) { return c.pipeline.Validate(); };
  const auto learner = [](const C& c) { return core::ValidateLearnerConfig(c.learner); };
  return {
      {"pipeline.preprocess.voxel_leaf_m", [](C& c) { c.pipeline.preprocess.voxel_leaf_m = -1; },
       pipeline},
      {"pipeline.primgeom.normal_neighbours",
       [](C& c) { c.pipeline.primgeom.normal_neighbours = 2; }, pipeline},
      {"pipeline.descriptor.pair_samples", [](C& c) { c.pipeline.descriptor.pair_samples = 0; },
       pipeline},
      {"pipeline.isolation.min_surround_sides",
       [](C& c) { c.pipeline.isolation.min_surround_sides = 5; }, pipeline},
      {"pipeline.isolation.border_margin_m",
       [](C& c) { c.pipeline.isolation.border_margin_m = -1; }, pipeline},
      {"pipeline.isolation.surfaces.normal_window_px",
       [](C& c) { c.pipeline.isolation.surfaces.normal_window_px = 0; }, pipeline},
      {"pipeline.large_objects.min_extent_m",
       [](C& c) { c.pipeline.large_objects.min_extent_m = 0; }, pipeline},
      {"learner.k", [](C& c) { c.learner.k = 0; }, learner},
      {"learner.similarity_config.icp_error_scale_m",
       [](C& c) { c.learner.similarity_config.icp_error_scale_m = 0; }, learner},
      {"fusion.max_views", [](C& c) { c.fusion.max_views = 0; },
       [](const C& c) { return c.fusion.Validate(); }},
      {"fusion.inlier_distance_m", [](C& c) { c.fusion.overlap.inlier_distance_m = 0; },
       [](const C& c) { return c.fusion.Validate(); }},
      {"scene.support.distance_m", [](C& c) { c.scene.plane_distance_m = 0; },
       [](const C& c) { return c.scene.Validate(); }},
      {"scene.max_depth_m", [](C& c) { c.scene.max_depth_m = -2; },
       [](const C& c) { return c.scene.Validate(); }},
      {"scene.clustering.normal_radius_m", [](C& c) { c.scene.normal_radius_m = 0; },
       [](const C& c) { return c.scene.Validate(); }},
      {"scene.occlusion.depth_step_m", [](C& c) { c.scene.occlusion_depth_step_m = -0.01f; },
       [](const C& c) { return c.scene.Validate(); }},
      {"scene.support.up_hint", [](C& c) { c.scene.up_hint.x() = NAN; },
       [](const C& c) { return c.scene.Validate(); }},
      {"open_set.min_agreement", [](C& c) { c.open_set.min_agreement = 2; },
       [](const C& c) { return c.open_set.Validate(); }},
      {"postgresql.statement_timeout_ms", [](C& c) { c.postgresql.statement_timeout_ms = -1; },
       [](const C& c) { return c.postgresql.Validate(); }},
      {"postgresql.max_connections", [](C& c) { c.postgresql.max_connections = 0; },
       [](const C& c) { return c.postgresql.Validate(); }},
      {"postgresql.connect_timeout_s", [](C& c) { c.postgresql.connect_timeout_s = 0; },
       [](const C& c) { return c.postgresql.Validate(); }},
      {"capture.frames", [](C& c) { c.capture.frames = 31; },
       [](const C& c) { return c.capture.Validate(); }},
      {"limits.max_labels", [](C& c) { c.limits.max_labels = 0; },
       [](const C& c) { return c.limits.Validate(); }},
      {"security.tls_cert_file", [](C& c) { c.security.tls_cert_file = "cert.pem"; },
       [](const C& c) { return c.security.Validate(); }},
      {"metrics.listen", [](C& c) { c.metrics.listen = "9464"; },
       [](const C& c) { return c.metrics.Validate(); }},
      {"review.max_entries", [](C& c) { c.review.max_entries = 0; },
       [](const C& c) { return c.review.Validate(); }},
      {"review.confidence_below", [](C& c) { c.review.confidence_below = 1.5; },
       [](const C& c) { return c.review.Validate(); }},
      {"log_level", [](C& c) { c.log_level = "loud"; }, nullptr},
  };
}

TEST(ConfigValidation, TheDefaultsAndTheShippedFileAreValid) {
  EXPECT_TRUE(ValidateDaemonConfig(server::DaemonConfig{}).ok());
  auto shipped = LoadDaemonConfigFile(kShipped);
  ASSERT_TRUE(shipped.ok()) << shipped.status().ToString();
  const core::Status st = ValidateDaemonConfig(*shipped);
  EXPECT_TRUE(st.ok()) << st.ToString();
}

TEST(ConfigValidation, EachBadFieldIsNamedByItsKeyInTheFile) {
  for (const BadField& bad : BadFields()) {
    server::DaemonConfig config;
    bad.spoil(config);
    const core::Status st = ValidateDaemonConfig(config);
    EXPECT_EQ(st.code(), core::StatusCode::kInvalidArgument) << bad.key;
    EXPECT_EQ(st.message().rfind(bad.key + ": ", 0), 0u) << st.message();
    EXPECT_TRUE(ShippedFileHasKey(bad.key)) << bad.key << " is not a key of " << kShipped;
    if (bad.part) {
      const core::Status own = bad.part(config);
      EXPECT_EQ(own.message(), st.message()) << "the composition adds or changes a check";
      EXPECT_TRUE(bad.part(server::DaemonConfig{}).ok()) << bad.key;
    }
  }
}

TEST(ConfigValidation, TheFurnitureProfileChangesOnlyItsFourKeys) {
  auto furniture = LoadDaemonConfigFile(std::string(PROJECT_SOURCE_DIR) + "/config/furniture.yaml");
  ASSERT_TRUE(furniture.ok()) << furniture.status().ToString();
  EXPECT_TRUE(ValidateDaemonConfig(*furniture).ok());
  server::DaemonConfig expected;
  EXPECT_FLOAT_EQ(furniture->pipeline.preprocess.voxel_leaf_m, 0.02f);
  EXPECT_FALSE(furniture->pipeline.descriptor.absolute_size);
  EXPECT_EQ(furniture->pipeline.isolation.max_background_planes, 2);
  EXPECT_TRUE(furniture->pipeline.isolation.surfaces.enabled);
  EXPECT_EQ(furniture->pipeline.isolation.surfaces.normal_window_px,
            expected.pipeline.isolation.surfaces.normal_window_px);
  EXPECT_EQ(furniture->learner.k, expected.learner.k);
}

TEST(ConfigValidation, TheSurfaceSplitKeysAreReadAndUnknownOnesRefused) {
  auto parsed = ParseDaemonConfig(
      "pipeline:\n  isolation:\n    surfaces:\n      enabled: true\n      normal_window_px: 3\n");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_TRUE(parsed->pipeline.isolation.surfaces.enabled);
  EXPECT_EQ(parsed->pipeline.isolation.surfaces.normal_window_px, 3);
  EXPECT_FALSE(ParseDaemonConfig("pipeline:\n  isolation:\n    surfaces:\n      window: 3\n").ok());
}

TEST(ConfigValidation, AFileWithABadValueIsRefusedByLoadAndValidate) {
  auto parsed = ParseDaemonConfig("scene:\n  support:\n    distance_m: -0.01\n");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(ValidateDaemonConfig(*parsed).message(), "scene.support.distance_m: must be positive");
}

}  // namespace
}  // namespace affordance::config
