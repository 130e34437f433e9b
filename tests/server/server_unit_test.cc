// Unit tests of the daemon's building blocks: config loading, manifests, status mapping, upload
// decoding, timed description.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "config/config_loader.h"
#include "config/manifest.h"
#include "core/eval/crop_evaluation.h"
#include "core/io/cloud_reader.h"
#include "core/virtual_sensor/furniture_room.h"
#include "engine/describe_timed.h"
#include "server/cloud_decode.h"
#include "server/status_mapping.h"

namespace affordance {
namespace {

// ---- config ---------------------------------------------------------------------------------

TEST(ConfigLoader, EmptyDocumentGivesTheDefaults) {
  auto config = config::ParseDaemonConfig("");
  ASSERT_TRUE(config.ok()) << config.status().message();
  const server::DaemonConfig defaults;
  EXPECT_EQ(config->listen, "127.0.0.1:50051");
  EXPECT_EQ(config->limits.max_cloud_bytes, defaults.limits.max_cloud_bytes);
  EXPECT_EQ(config->learner.k, defaults.learner.k);
  EXPECT_TRUE(config::ValidateDaemonConfig(*config).ok());
}

TEST(ConfigLoader, ValuesReachCoreStructs) {
  auto config = config::ParseDaemonConfig(
      "listen: 0.0.0.0:6000\n"
      "pipeline:\n  preprocess:\n    voxel_leaf_m: 0.02\n    crop: {min_m: [-1, -2, 0], "
      "max_m: [1, 2, 3]}\n  primgeom:\n    min_cluster_points: 120\n"
      "learner:\n  learner: ib3\n  similarity: primgeom-heuristic\n  k: 5\n"
      "  similarity_config:\n    icp:\n      max_iterations: 7\n");
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_EQ(config->listen, "0.0.0.0:6000");
  EXPECT_FLOAT_EQ(config->pipeline.preprocess.voxel_leaf_m, 0.02f);
  ASSERT_TRUE(config->pipeline.preprocess.crop.has_value());
  EXPECT_FLOAT_EQ(config->pipeline.preprocess.crop->min_m.y(), -2.f);
  EXPECT_FLOAT_EQ(config->pipeline.preprocess.crop->max_m.z(), 3.f);
  EXPECT_EQ(config->pipeline.primgeom.min_cluster_points, 120);
  EXPECT_EQ(config->learner.learner, core::LearnerKind::kIb3);
  EXPECT_EQ(config->learner.similarity, core::SimilarityKind::kPrimGeomHeuristic);
  EXPECT_EQ(config->learner.k, 5);
  EXPECT_EQ(config->learner.similarity_config.icp.max_iterations, 7);
}

TEST(ConfigLoader, UnknownKeysNameTheirPath) {
  auto top = config::ParseDaemonConfig("lisen: x\n");
  ASSERT_FALSE(top.ok());
  EXPECT_NE(top.status().message().find("lisen"), std::string::npos);
  auto nested = config::ParseDaemonConfig(
      "learner:\n  similarity_config:\n    icp:\n"
      "      max_iteration: 3\n");
  ASSERT_FALSE(nested.ok());
  EXPECT_EQ(nested.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(nested.status().message().find("learner.similarity_config.icp.max_iteration"),
            std::string::npos)
      << nested.status().message();
}

TEST(ConfigLoader, WrongTypesAndNamesAreErrors) {
  for (const char* yaml : {"learner:\n  k: three\n", "limits:\n  max_cloud_bytes: -5\n",
                           "learner:\n  similarity: telepathy\n", "learner:\n  learner: ib9\n",
                           "pipeline:\n  preprocess:\n    crop: {min_m: [1, 2]}\n",
                           "pipeline: [1, 2]\n", "listen: [\n"}) {
    auto config = config::ParseDaemonConfig(yaml);
    EXPECT_FALSE(config.ok()) << yaml;
  }
  auto typed = config::ParseDaemonConfig("learner:\n  k: three\n");
  EXPECT_NE(typed.status().message().find("learner.k"), std::string::npos);
}

TEST(ConfigLoader, ValidationRejectsNonsense) {
  for (const char* yaml :
       {"learner:\n  k: 0\n", "listen: nohost\n", "limits:\n  max_concurrent_requests: 0\n",
        "log_level: loud\n",
        "pipeline:\n  preprocess:\n    crop: {min_m: [1, 1, 1], max_m: [0, 2, 2]}\n"}) {
    auto config = config::ParseDaemonConfig(yaml);
    ASSERT_TRUE(config.ok()) << yaml;
    EXPECT_FALSE(config::ValidateDaemonConfig(*config).ok()) << yaml;
  }
}

TEST(ConfigLoader, IsolationKeysReachTheCoreAndAreValidated) {
  auto config = config::ParseDaemonConfig(
      "pipeline:\n  isolation:\n    enabled: false\n    max_background_planes: 2\n"
      "    pick: centred\n    surround_margin_m: 0.02\n");
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_FALSE(config->pipeline.isolation.enabled);
  EXPECT_EQ(config->pipeline.isolation.max_background_planes, 2);
  EXPECT_EQ(config->pipeline.isolation.pick, core::IsolationPick::kCentred);
  EXPECT_FLOAT_EQ(config->pipeline.isolation.surround_margin_m, 0.02f);
  EXPECT_TRUE(config::ValidateDaemonConfig(*config).ok());
  EXPECT_FALSE(config::ParseDaemonConfig("pipeline:\n  isolation:\n    pick: nearest\n").ok());
  auto bad = config::ParseDaemonConfig("pipeline:\n  isolation:\n    min_surround_sides: 5\n");
  ASSERT_TRUE(bad.ok());
  const core::Status st = config::ValidateDaemonConfig(*bad);
  EXPECT_EQ(st.message().rfind("pipeline.isolation.min_surround_sides:", 0), 0u) << st.message();
}

TEST(ConfigLoader, StudyPresetStartsFromTheStudysPrimGeom) {
  auto config = config::ParseDaemonConfig(
      "pipeline:\n  primgeom:\n    preset: study\n    ransac_iterations: 77\n");
  ASSERT_TRUE(config.ok()) << config.status().message();
  const core::PrimGeomConfig study = core::StudyPrimGeomConfig();
  EXPECT_EQ(config->pipeline.primgeom.min_cluster_points, study.min_cluster_points);
  EXPECT_EQ(config->pipeline.primgeom.max_primitives_per_cluster, study.max_primitives_per_cluster);
  EXPECT_EQ(config->pipeline.primgeom.ransac_iterations, 77);
  EXPECT_FALSE(config::ParseDaemonConfig("pipeline:\n  primgeom:\n    preset: x\n").ok());
}

TEST(ConfigLoader, RelativePathsAreRelativeToTheFile) {
  auto config =
      config::ParseDaemonConfig("store: kb.db\nseed_manifest: ../seed/m.csv\n", "/etc/affordance");
  ASSERT_TRUE(config.ok());
  EXPECT_EQ(config->store_path, "/etc/affordance/kb.db");
  EXPECT_EQ(config->seed_manifest, "/etc/seed/m.csv");
  auto absolute = config::ParseDaemonConfig("store: /var/kb.db\n", "/etc/affordance");
  EXPECT_EQ(absolute->store_path, "/var/kb.db");
}

// The shipped, documented config states the built-in defaults (apart from paths) and its seed
// manifest exists.
TEST(ConfigLoader, ShippedDefaultFileMatchesTheDefaults) {
  const std::string path = std::string(TEST_DATA_DIR) + "/../../config/affordanced.yaml";
  auto config = config::LoadDaemonConfigFile(path);
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_TRUE(config::ValidateDaemonConfig(*config).ok());
  server::DaemonConfig defaults;
  EXPECT_EQ(config->listen, defaults.listen);
  EXPECT_EQ(config->server_threads, defaults.server_threads);
  EXPECT_EQ(config->limits.max_cloud_bytes, defaults.limits.max_cloud_bytes);
  EXPECT_EQ(config->limits.max_concurrent_requests, defaults.limits.max_concurrent_requests);
  const auto &p = config->pipeline, &q = defaults.pipeline;
  EXPECT_EQ(p.preprocess.voxel_leaf_m, q.preprocess.voxel_leaf_m);
  EXPECT_EQ(p.preprocess.min_points, q.preprocess.min_points);
  EXPECT_EQ(p.primgeom.cluster_tolerance_m, q.primgeom.cluster_tolerance_m);
  EXPECT_EQ(p.primgeom.min_cluster_points, q.primgeom.min_cluster_points);
  EXPECT_EQ(p.primgeom.ransac_iterations, q.primgeom.ransac_iterations);
  EXPECT_EQ(p.primgeom.distance_threshold_m, q.primgeom.distance_threshold_m);
  EXPECT_EQ(p.primgeom.max_plane_area_m2, q.primgeom.max_plane_area_m2);
  EXPECT_EQ(p.primgeom.max_primitives_per_cluster, q.primgeom.max_primitives_per_cluster);
  EXPECT_EQ(p.primgeom.plane_uses_normals, q.primgeom.plane_uses_normals);
  EXPECT_EQ(p.primgeom.ransac_preview_points, q.primgeom.ransac_preview_points);
  EXPECT_EQ(p.primgeom.simpler_model_margin, q.primgeom.simpler_model_margin);
  EXPECT_EQ(p.primgeom.reject_implausible_shapes, q.primgeom.reject_implausible_shapes);
  EXPECT_EQ(p.isolation.enabled, q.isolation.enabled);
  EXPECT_EQ(p.isolation.max_background_planes, q.isolation.max_background_planes);
  EXPECT_EQ(p.isolation.min_surround_sides, q.isolation.min_surround_sides);
  EXPECT_EQ(p.isolation.min_side_share, q.isolation.min_side_share);
  EXPECT_EQ(p.isolation.min_object_to_plane, q.isolation.min_object_to_plane);
  EXPECT_EQ(p.isolation.surround_margin_m, q.isolation.surround_margin_m);
  EXPECT_EQ(p.isolation.pick, q.isolation.pick);
  EXPECT_EQ(p.primgeom.min_cone_half_angle_rad, q.primgeom.min_cone_half_angle_rad);
  EXPECT_EQ(p.primgeom.max_cone_half_angle_rad, q.primgeom.max_cone_half_angle_rad);
  EXPECT_EQ(p.primgeom.max_apex_to_extent, q.primgeom.max_apex_to_extent);
  EXPECT_EQ(p.descriptor.pair_samples, q.descriptor.pair_samples);
  const auto &f = config->fusion, &g = defaults.fusion;
  EXPECT_EQ(f.max_views, g.max_views);
  EXPECT_EQ(f.registration_leaf_m, g.registration_leaf_m);
  EXPECT_EQ(f.merge_leaf_m, g.merge_leaf_m);
  EXPECT_EQ(f.min_overlap, g.min_overlap);
  EXPECT_EQ(f.overlap.inlier_distance_m, g.overlap.inlier_distance_m);
  const auto &l = config->learner, &m = defaults.learner;
  EXPECT_EQ(l.learner, m.learner);
  EXPECT_EQ(l.similarity, m.similarity);
  EXPECT_EQ(l.rerank, m.rerank);
  EXPECT_EQ(l.shortlist, m.shortlist);
  EXPECT_EQ(l.fuse_descriptor, m.fuse_descriptor);
  EXPECT_EQ(l.k, m.k);
  EXPECT_EQ(l.ib3_accept_z, m.ib3_accept_z);
  EXPECT_EQ(l.ib3_drop_z, m.ib3_drop_z);
  EXPECT_EQ(l.similarity_config.icp.max_iterations, m.similarity_config.icp.max_iterations);
  EXPECT_EQ(l.similarity_config.icp.max_correspondence_distance_m,
            m.similarity_config.icp.max_correspondence_distance_m);
  EXPECT_EQ(l.similarity_config.icp.transformation_epsilon,
            m.similarity_config.icp.transformation_epsilon);
  EXPECT_EQ(l.similarity_config.icp_error_scale_m, m.similarity_config.icp_error_scale_m);
  auto seeds = config::ReadManifestFile(config->seed_manifest);
  ASSERT_TRUE(seeds.ok()) << seeds.status().message();
  EXPECT_FALSE(seeds->empty());
}

// ---- manifest -------------------------------------------------------------------------------

TEST(Manifest, ParsesHeaderColumnsMultiLabelsAndRelativePaths) {
  auto entries = config::ParseManifest(
      "label,frame,file\nbox,f0,a.pcd\n\n# comment\ncup;graspable,f1,/abs/b.pcd\n", "/data");
  ASSERT_TRUE(entries.ok()) << entries.status().message();
  ASSERT_EQ(entries->size(), 2u);
  EXPECT_EQ((*entries)[0].file, "/data/a.pcd");
  EXPECT_EQ((*entries)[0].labels, std::vector<std::string>{"box"});
  EXPECT_EQ((*entries)[1].file, "/abs/b.pcd");
  EXPECT_EQ((*entries)[1].labels, (std::vector<std::string>{"cup", "graspable"}));
  EXPECT_EQ((*entries)[1].line, 5);
}

TEST(Manifest, MalformedLinesNameTheLine) {
  auto missing = config::ParseManifest("file,label\na.pcd,box\nb.pcd\n", "");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("line 3"), std::string::npos);
  EXPECT_FALSE(config::ParseManifest("file,label\nc.pcd, ;\n", "").ok());
  EXPECT_EQ(config::ReadManifestFile("/nonexistent/m.csv").status().code(),
            core::StatusCode::kNotFound);
}

TEST(Manifest, SampleManifestsListExistingFiles) {
  for (const char* name : {"manifest.csv", "heldout.csv"}) {
    auto entries = config::ReadManifestFile(std::string(TEST_DATA_DIR) + "/osd_sample/" + name);
    ASSERT_TRUE(entries.ok()) << entries.status().message();
    for (const auto& e : *entries) EXPECT_TRUE(std::ifstream(e.file).good()) << e.file;
  }
}

// ---- status mapping -------------------------------------------------------------------------

TEST(StatusMapping, EveryCoreCodeHasItsGrpcCode) {
  using C = core::StatusCode;
  using G = grpc::StatusCode;
  const std::vector<std::pair<C, G>> pairs = {{C::kOk, G::OK},
                                              {C::kInvalidArgument, G::INVALID_ARGUMENT},
                                              {C::kNotFound, G::NOT_FOUND},
                                              {C::kResourceExhausted, G::RESOURCE_EXHAUSTED},
                                              {C::kFailedPrecondition, G::FAILED_PRECONDITION},
                                              {C::kUnavailable, G::UNAVAILABLE},
                                              {C::kCancelled, G::CANCELLED},
                                              {C::kDeadlineExceeded, G::DEADLINE_EXCEEDED},
                                              {C::kDataLoss, G::DATA_LOSS},
                                              {C::kInternal, G::INTERNAL}};
  for (const auto& [core_code, grpc_code] : pairs) {
    EXPECT_EQ(server::ToGrpcCode(core_code), grpc_code);
  }
  const grpc::Status s = server::ToGrpcStatus(core::NotFound("no instance 7"));
  EXPECT_EQ(s.error_code(), G::NOT_FOUND);
  EXPECT_EQ(s.error_message(), "no instance 7");
  EXPECT_TRUE(server::ToGrpcStatus(core::Status::Ok()).ok());
}

// ---- upload decoding ------------------------------------------------------------------------

TEST(CloudDecode, RawCloudRoundTripsAndChecksShape) {
  server::Limits limits;
  v1::Cloud upload;
  auto* raw = upload.mutable_raw();
  for (int i = 0; i < 12; ++i) raw->add_xyz(0.5f * i);
  raw->set_width(2);
  raw->set_height(2);
  auto cloud = server::DecodeCloud(upload, limits);
  ASSERT_TRUE(cloud.ok()) << cloud.status().message();
  EXPECT_EQ(cloud->width, 2u);
  EXPECT_EQ(cloud->height, 2u);
  ASSERT_EQ(cloud->size(), 4u);
  EXPECT_EQ(cloud->points[3], core::Point(4.5f, 5.f, 5.5f));
  raw->set_width(3);
  EXPECT_EQ(server::DecodeCloud(upload, limits).status().code(),
            core::StatusCode::kInvalidArgument);
  limits.max_points = 3;
  raw->set_width(2);
  EXPECT_EQ(server::DecodeCloud(upload, limits).status().code(),
            core::StatusCode::kResourceExhausted);
}

TEST(CloudDecode, FileBytesAreBoundedAndParsed) {
  server::Limits limits;
  limits.max_cloud_bytes = 2048;
  v1::Cloud upload;
  EXPECT_EQ(server::DecodeCloud(upload, limits).status().code(),
            core::StatusCode::kInvalidArgument);  // nothing set
  upload.set_file("");
  EXPECT_EQ(server::DecodeCloud(upload, limits).status().code(),
            core::StatusCode::kInvalidArgument);
  upload.set_file(std::string(4096, ' '));
  EXPECT_EQ(server::DecodeCloud(upload, limits).status().code(),
            core::StatusCode::kResourceExhausted);
  upload.set_file(
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "POINTS 2\nDATA ascii\n1 2 3\n4 5 6\n");
  auto cloud = server::DecodeCloud(upload, limits);
  ASSERT_TRUE(cloud.ok()) << cloud.status().message();
  EXPECT_EQ(cloud->points[1], core::Point(4, 5, 6));
}

// Well-formed files that declare no points (the fuzzer's PLY finding, and its PCD twin) are
// INVALID_ARGUMENT naming the cause, not an empty cloud handed to the pipeline.
TEST(CloudDecode, FilesWithoutPointsAreInvalid) {
  const server::Limits limits;
  for (const char* file :
       {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
        "POINTS 0\nDATA ascii\n"}) {
    v1::Cloud upload;
    upload.set_file(file);
    const auto cloud = server::DecodeCloud(upload, limits);
    ASSERT_FALSE(cloud.ok()) << file;
    EXPECT_EQ(cloud.status().code(), core::StatusCode::kInvalidArgument) << file;
    EXPECT_NE(cloud.status().message().find("no points"), std::string::npos)
        << cloud.status().message();
  }
}

// ---- timed description ----------------------------------------------------------------------

// Reference: core::Describe on the same cloud. The two-stage timed path must give the same
// representation (so the daemon answers as the offline pipeline does): mOSD objects, and a
// furniture box crop (organized, large: the large-object profile and its surface split).
TEST(DescribeTimed, EqualsCoreDescribe) {
  core::PipelineConfig config;
  std::vector<std::pair<std::string, core::Cloud>> clouds;
  for (const char* name : {"learn8_obj2.pcd", "learn38_obj2.pcd", "learn9_obj1.pcd"}) {
    auto cloud =
        core::ReadCloudFile(std::string(TEST_DATA_DIR) + "/osd_sample/" + std::string(name));
    ASSERT_TRUE(cloud.ok()) << cloud.status().message();
    clouds.emplace_back(name, *cloud);
  }
  const auto room = core::GenerateFurnitureRoom({}, 1);
  ASSERT_TRUE(room.ok());
  const std::uint32_t piece = core::kWallInstance + 1;
  const auto pose = core::InstanceViews(*room, piece, 1, core::ViewSamplingConfig{}.furniture, 5);
  ASSERT_TRUE(pose.ok());
  const auto view = core::RenderRoomView(*room, pose->front(), core::DepthSensorConfig{}, 5);
  ASSERT_TRUE(view.ok());
  clouds.emplace_back("furniture crop", core::CropAroundObject(*view, piece, 0.1f, 1).image);
  ASSERT_TRUE(clouds.back().second.organized());
  ASSERT_TRUE(core::TakesLargeObjectProfile(clouds.back().second, config.large_objects));
  for (const auto& [name, cloud] : clouds) {
    auto reference = core::Describe(cloud, config);
    engine::DescribeTiming timing;
    auto timed = engine::DescribeTimed(cloud, config, &timing);
    ASSERT_TRUE(reference.ok() && timed.ok()) << name;
    EXPECT_EQ(timed->cloud, reference->cloud) << name;
    EXPECT_EQ(timed->descriptor, reference->descriptor) << name;
    ASSERT_EQ(timed->primitives.size(), reference->primitives.size()) << name;
    for (std::size_t i = 0; i < timed->primitives.size(); ++i) {
      EXPECT_EQ(timed->primitives[i].type, reference->primitives[i].type);
      EXPECT_EQ(timed->primitives[i].inliers, reference->primitives[i].inliers);
      EXPECT_EQ(timed->primitives[i].coefficients, reference->primitives[i].coefficients);
    }
    EXPECT_GE(timing.preprocess_ms, 0);
    EXPECT_GE(timing.describe_ms, 0);
  }
  core::Cloud nan_cloud;
  nan_cloud.points.assign(20, core::Point::Constant(std::nanf("")));
  nan_cloud.width = 20;
  engine::DescribeTiming timing;
  EXPECT_EQ(engine::DescribeTimed(nan_cloud, config, &timing).status().code(),
            core::StatusCode::kInvalidArgument);
}

// Internal failures reach the client as what to do, never as SQL text or file names.
TEST(StatusMapping, InternalDetailsStayInTheDaemonsLog) {
  for (const core::Status& internal :
       {core::Internal("sqlite3_step(INSERT INTO instances ...): disk I/O error"),
        core::DataLoss("/var/lib/affordance/knowledge.db-journal: crc mismatch")}) {
    const grpc::Status s = server::ToGrpcStatus(internal);
    EXPECT_EQ(s.error_code(), server::ToGrpcCode(internal.code()));
    EXPECT_EQ(s.error_message().find("sqlite"), std::string::npos) << s.error_message();
    EXPECT_EQ(s.error_message().find("/var/lib"), std::string::npos) << s.error_message();
    EXPECT_NE(s.error_message().find("log"), std::string::npos) << s.error_message();
  }
}

}  // namespace
}  // namespace affordance
