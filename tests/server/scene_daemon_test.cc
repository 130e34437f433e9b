// Integration tests of ClassifyScene and Capture on the real affordanced / affordance binaries:
// a real mOSD frame (tests/data/osd_scene/learn0.pcd, per-point ground truth) segmented and
// classified through the daemon; the Kinect paths without a Kinect and through Debian's fakenect
// replay library (reference: core's ReplaySource + DepthToCloudAveraged on the same PGMs).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "config/manifest.h"
#include "core/capture/depth_to_cloud.h"
#include "core/capture/replay_source.h"
#include "core/eval/scene_evaluation.h"
#include "core/io/cloud_reader.h"
#include "daemon_process.h"
#include "json_doc.h"

namespace affordance::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kConfig = "log_level: info\nseed_manifest: ''\n";
const std::string kFrame = std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd";
const std::string kRecording = std::string(TEST_DATA_DIR) + "/kinect/fakenect-nyu-replay";

std::unique_ptr<grpc::ClientContext> Context(int seconds = 300) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return context;
}

void TeachSample(v1::Affordance::Stub& stub) {
  auto entries = config::ReadManifestFile(SampleDir() + "/manifest.csv");
  ASSERT_TRUE(entries.ok()) << entries.status().message();
  for (const auto& entry : *entries) {
    v1::TeachRequest request;
    request.mutable_cloud()->set_file(ReadFile(entry.file));
    for (const auto& l : entry.labels) request.add_labels(l);
    request.set_force_store(true);
    v1::TeachResponse response;
    ASSERT_TRUE(stub.Teach(Context().get(), request, &response).ok()) << entry.file;
  }
}

grpc::Status ClassifyScene(v1::Affordance::Stub& stub, const std::string& bytes,
                           v1::ClassifySceneResponse* response, bool include_cloud = false) {
  v1::ClassifySceneRequest request;
  request.mutable_cloud()->set_file(bytes);
  request.set_include_cloud(include_cloud);
  return stub.ClassifyScene(Context().get(), request, response);
}

bool SameFloat(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

class SceneDaemonTest : public ::testing::Test {
 protected:
  TempDir dir_;
};

TEST_F(SceneDaemonTest, ClassifySceneRecoversTheFramesObjectsWithLabelsAndIndices) {
  Daemon daemon(dir_.path(), kConfig);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  TeachSample(*stub);

  const std::string bytes = ReadFile(kFrame);
  auto frame = core::ReadCloud(bytes);
  ASSERT_TRUE(frame.ok()) << frame.status().ToString();
  ASSERT_EQ(frame->label.size(), frame->size());

  v1::ClassifySceneResponse r;
  grpc::Status status = ClassifyScene(*stub, bytes, &r, /*include_cloud=*/true);
  ASSERT_TRUE(status.ok()) << status.error_message() << daemon.log();
  EXPECT_EQ(r.width(), 640u);
  EXPECT_EQ(r.height(), 480u);
  EXPECT_EQ(r.input_points(), frame->size());
  EXPECT_TRUE(r.support().found());
  ASSERT_GE(r.objects_size(), 2);
  EXPECT_GE(r.timing().total_ms(), r.timing().segment_ms());

  // The returned cloud is the one the indices refer to.
  auto returned = core::ReadCloud(r.cloud_pcd());
  ASSERT_TRUE(returned.ok());
  EXPECT_EQ(returned->size(), frame->size());

  const std::set<std::string> taught = {"box", "cylinder"};
  std::map<std::uint32_t, std::size_t> truth_sizes;  // ground-truth object -> points
  for (std::size_t i = 0; i < frame->size(); ++i) {
    if (frame->label[i] >= 10 && frame->points[i].allFinite()) ++truth_sizes[frame->label[i] / 10];
  }
  ASSERT_GE(truth_sizes.size(), 2u);
  std::map<std::uint32_t, double> best_iou;
  for (const v1::SceneObject& o : r.objects()) {
    EXPECT_TRUE(o.error().empty()) << o.error();
    ASSERT_GT(o.labels_size(), 0);
    EXPECT_TRUE(taught.count(o.labels(0).label())) << o.labels(0).label();
    ASSERT_FALSE(o.predicted().empty());
    ASSERT_GT(o.nearest_size(), 0);
    ASSERT_EQ(static_cast<std::uint64_t>(o.indices_size()), o.points());
    // Indices: ascending, in range, valid points; the centroid is their mean.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::map<std::uint32_t, std::size_t> overlap;
    for (int i = 0; i < o.indices_size(); ++i) {
      const std::uint32_t index = o.indices(i);
      ASSERT_LT(index, frame->size());
      if (i > 0) {
        ASSERT_LT(o.indices(i - 1), index);
      }
      ASSERT_TRUE(frame->points[index].allFinite());
      sum += frame->points[index].cast<double>();
      if (frame->label[index] >= 10) ++overlap[frame->label[index] / 10];
    }
    ASSERT_EQ(o.centroid_size(), 3);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(o.centroid(c), sum[c] / o.points(), 1e-3);
    ASSERT_EQ(o.box().axes_size(), 9);
    ASSERT_EQ(o.box().extents_m_size(), 3);
    EXPECT_GE(o.box().extents_m(0), o.box().extents_m(1));
    for (const auto& [id, common] : overlap) {
      const double iou =
          static_cast<double>(common) / static_cast<double>(truth_sizes[id] + o.points() - common);
      best_iou[id] = std::max(best_iou[id], iou);
    }
  }
  // Ground truth: every labelled object of the frame is recovered by one segment (IoU >= 0.5).
  for (const auto& [id, size] : truth_sizes) {
    EXPECT_GE(best_iou[id], 0.5) << "object " << id << " (" << size << " points)";
  }

  // The CLI: --json objects and a PNG rendered from the reply.
  const std::string png = dir_.File("scene.png");
  CommandResult cli = daemon.Cli({"--json", "classify", "--scene", kFrame, "--render", png});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  json j = json::parse(cli.out);
  ASSERT_EQ(j["objects"].size(), static_cast<std::size_t>(r.objects_size()));
  for (std::size_t k = 0; k < j["objects"].size(); ++k) {
    const json& o = j["objects"][k];
    EXPECT_EQ(o["point_count"].get<std::uint64_t>(), r.objects(static_cast<int>(k)).points());
    EXPECT_EQ(o["index_count"], o["point_count"]);
    ASSERT_EQ(o["centroid"].size(), 3u);
    ASSERT_FALSE(o["labels"].empty());
    EXPECT_TRUE(o["labels"][0].contains("label"));
    EXPECT_TRUE(o["labels"][0].contains("score"));
  }
  const std::string image = ReadFile(png);
  ASSERT_GT(image.size(), 33u);
  EXPECT_EQ(image.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(image.substr(12, 4), "IHDR");
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(image[at])) << 24) |
           (std::uint32_t(std::uint8_t(image[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(image[at + 2])) << 8) | std::uint8_t(image[at + 3]);
  };
  EXPECT_GT(be32(16), 0u);  // width
  EXPECT_GT(be32(20), 0u);  // height

  CommandResult text = daemon.Cli({"classify", "--scene", kFrame});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("centroid"), std::string::npos) << text.out;
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

TEST_F(SceneDaemonTest, BadScenesGetTheirCodesAndTheDaemonKeepsServing) {
  Daemon daemon(dir_.path(), kConfig);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  v1::ClassifySceneResponse r;
  // Empty knowledge base: refused before any work.
  EXPECT_EQ(ClassifyScene(*stub, ReadFile(kFrame), &r).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  TeachSample(*stub);

  v1::ClassifySceneRequest no_cloud;
  EXPECT_EQ(stub->ClassifyScene(Context().get(), no_cloud, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(ClassifyScene(*stub, "garbage that is not a point cloud", &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  std::string truncated = ReadFile(kFrame);
  truncated.resize(truncated.size() / 2);
  EXPECT_EQ(ClassifyScene(*stub, truncated, &r).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::ClassifySceneRequest all_nan;
  v1::RawCloud* raw = all_nan.mutable_cloud()->mutable_raw();
  raw->set_width(8);
  raw->set_height(4);
  for (int i = 0; i < 8 * 4 * 3; ++i) raw->add_xyz(std::nanf(""));
  EXPECT_EQ(stub->ClassifyScene(Context().get(), all_nan, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  v1::ClassifySceneRequest bad_option;
  bad_option.mutable_cloud()->set_file(ReadFile(kFrame));
  bad_option.mutable_options()->set_similarity("nonsense");
  EXPECT_EQ(stub->ClassifyScene(Context().get(), bad_option, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  v1::ClassifySceneRequest bad_source;
  bad_source.set_source(static_cast<v1::CloudSource>(7));
  EXPECT_EQ(stub->ClassifyScene(Context().get(), bad_source, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  EXPECT_EQ(daemon.Health(), "SERVING");
  EXPECT_TRUE(ClassifyScene(*stub, ReadFile(kFrame), &r).ok());
  CommandResult usage = daemon.Cli({"classify", "--scene", kFrame, kFrame});
  EXPECT_EQ(usage.exit_code, 2) << usage.err;  // usage: one scene at a time
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

TEST_F(SceneDaemonTest, WithoutAKinectCaptureIsFailedPreconditionAndUploadsStillWork) {
  Daemon daemon(dir_.path(), kConfig);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  TeachSample(*stub);

  for (int attempt = 0; attempt < 2; ++attempt) {  // the second call retries opening
    v1::CaptureResponse capture;
    grpc::Status status = stub->Capture(Context().get(), v1::CaptureRequest(), &capture);
    ASSERT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << status.error_message();
    EXPECT_NE(status.error_message().find("no Kinect"), std::string::npos)
        << status.error_message();
  }
  v1::ClassifySceneRequest scene;
  scene.set_source(v1::CLOUD_SOURCE_KINECT);
  v1::ClassifySceneResponse scene_response;
  EXPECT_EQ(stub->ClassifyScene(Context().get(), scene, &scene_response).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  v1::ClassifyRequest kinect;
  kinect.set_source(v1::CLOUD_SOURCE_KINECT);
  v1::ClassifyResponse classified;
  EXPECT_EQ(stub->Classify(Context().get(), kinect, &classified).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  v1::CaptureRequest too_many;
  too_many.mutable_kinect()->set_frames(1000);
  v1::CaptureResponse capture;
  EXPECT_EQ(stub->Capture(Context().get(), too_many, &capture).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  CommandResult cli = daemon.Cli({"capture", "--out", dir_.File("frame.pcd")});
  EXPECT_NE(cli.exit_code, 0);
  EXPECT_NE(cli.err.find("no Kinect"), std::string::npos) << cli.err;
  EXPECT_FALSE(fs::exists(dir_.File("frame.pcd")));

  // Uploads are unaffected.
  v1::ClassifyRequest upload;
  upload.mutable_cloud()->set_file(ReadFile(SampleDir() + "/learn8_obj2.pcd"));
  EXPECT_TRUE(stub->Classify(Context().get(), upload, &classified).ok());
  EXPECT_EQ(daemon.Health(), "SERVING");
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

// Sets environment variables for the daemon started in its scope (execv inherits environ).
class ScopedEnv {
 public:
  explicit ScopedEnv(std::map<std::string, std::string> values) : values_(std::move(values)) {
    for (const auto& [name, value] : values_) {
      const char* old = getenv(name.c_str());
      if (old) saved_[name] = old;
      setenv(name.c_str(), value.c_str(), 1);
    }
  }
  ~ScopedEnv() {
    for (const auto& [name, unused] : values_) {
      const auto s = saved_.find(name);
      if (s == saved_.end()) {
        unsetenv(name.c_str());
      } else {
        setenv(name.c_str(), s->second.c_str(), 1);
      }
    }
  }

 private:
  std::map<std::string, std::string> values_, saved_;
};

// fakenect replay of the shared recording from a private copy (only INDEX.txt and its files).
class FakenectDaemonTest : public SceneDaemonTest {
 protected:
  void SetUp() override {
    if (!fs::exists(kRecording + "/INDEX.txt")) {
      GTEST_SKIP() << "recording " << kRecording << " absent";
    }
    if (!fs::exists(std::string(FAKENECT_LIB_DIR) + "/libfreenect.so.0.5")) {
      GTEST_SKIP() << "fakenect library not installed in " << FAKENECT_LIB_DIR;
    }
    recording_ = dir_.File("recording");
    fs::create_directories(recording_);
    fs::copy_file(kRecording + "/INDEX.txt", recording_ + "/INDEX.txt");
    std::ifstream index(kRecording + "/INDEX.txt");
    for (std::string line; std::getline(index, line);) {
      if (!line.empty()) fs::copy_file(kRecording + "/" + line, recording_ + "/" + line);
    }
  }
  void StartReplayingDaemon(Daemon* daemon) {
    ScopedEnv env({{"LD_LIBRARY_PATH", FAKENECT_LIB_DIR},
                   {"FAKENECT_PATH", recording_},
                   {"FAKENECT_LOOP", "0"}});
    daemon->Start();
  }
  std::string recording_;
};

TEST_F(FakenectDaemonTest, CaptureReturnsTheOrganizedFrameCoreComputesFromTheSamePgms) {
  const std::string& recording = recording_;
  // Reference: the same two depth frames averaged by core, without libfreenect.
  auto replay = core::ReplaySource::Open(recording);
  ASSERT_TRUE(replay.ok()) << replay.status().ToString();
  auto frames = core::GrabFrames(**replay, 2, std::chrono::milliseconds(0));
  ASSERT_TRUE(frames.ok()) << frames.status().ToString();
  auto reference = core::DepthToCloudAveraged(*frames, core::CameraIntrinsics::KinectV1());
  ASSERT_TRUE(reference.ok());
  std::size_t reference_valid = 0;
  for (const auto& p : reference->points) reference_valid += p.allFinite() ? 1 : 0;

  Daemon daemon(dir_.path(), kConfig);
  StartReplayingDaemon(&daemon);
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();

  v1::CaptureRequest request;
  request.mutable_kinect()->set_frames(2);
  v1::CaptureResponse response;
  grpc::Status status = stub->Capture(Context(60).get(), request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message() << daemon.log();
  EXPECT_EQ(response.width(), 640u);
  EXPECT_EQ(response.height(), 480u);
  EXPECT_EQ(response.frames(), 2);
  EXPECT_EQ(response.valid_points(), reference_valid);
  EXPECT_EQ(response.valid_points(), 640u * 480u - 22199u);  // the recording's README

  auto cloud = core::ReadCloud(response.cloud_pcd());
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  ASSERT_EQ(cloud->width, 640u);
  ASSERT_EQ(cloud->height, 480u);
  ASSERT_EQ(cloud->size(), reference->size());
  EXPECT_EQ(cloud->rgb.size(), cloud->size());
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (!SameFloat(cloud->points[i][c], reference->points[i][c])) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0u);

  // The daemon survives the end of the replay and keeps serving uploads.
  TeachSample(*stub);
  v1::ClassifyRequest upload;
  upload.mutable_cloud()->set_file(ReadFile(SampleDir() + "/learn8_obj2.pcd"));
  v1::ClassifyResponse classified;
  EXPECT_TRUE(stub->Classify(Context().get(), upload, &classified).ok());
  EXPECT_EQ(daemon.Health(), "SERVING");
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

// `affordance --json capture` answers with the shape docs/CLI.md documents.
TEST_F(FakenectDaemonTest, CaptureAnswersWithTheDocumentedShape) {
  Daemon daemon(dir_.path(), kConfig);
  StartReplayingDaemon(&daemon);
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const auto documented = DocumentedExamples(std::string(TEST_DATA_DIR) + "/../../docs/CLI.md");
  ASSERT_TRUE(documented.count("capture"));
  CommandResult capture = daemon.Cli({"--json", "capture", "--out", dir_.File("one.pcd")});
  ASSERT_EQ(capture.exit_code, 0) << capture.err << daemon.log();
  EXPECT_EQ(ShapeDiff(Shape(documented.at("capture")), Shape(json::parse(capture.out)), "capture"),
            "");
  EXPECT_EQ(json::parse(capture.out)["valid_point_count"], 640u * 480u - 22199u);
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

TEST_F(FakenectDaemonTest, RecordWritesFramesAndAManifestWithAFileColumn) {
  Daemon daemon(dir_.path(), kConfig);
  StartReplayingDaemon(&daemon);
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const auto documented = DocumentedExamples(std::string(TEST_DATA_DIR) + "/../../docs/CLI.md");
  ASSERT_TRUE(documented.count("record"));
  const std::string out = dir_.File("recorded");
  CommandResult record = daemon.Cli({"--json", "record", out, "--frames", "2"});
  ASSERT_EQ(record.exit_code, 0) << record.err << daemon.log();
  EXPECT_EQ(json::parse(record.out)["frame_count"], 2);
  EXPECT_EQ(ShapeDiff(Shape(documented.at("record")), Shape(json::parse(record.out)), "record"),
            "");
  auto files = core::ReadSceneManifest(out + "/manifest.csv");
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  ASSERT_EQ(files->size(), 2u);
  for (const std::string& file : *files) {
    auto cloud = core::ReadCloudFile(file);
    ASSERT_TRUE(cloud.ok()) << file << ": " << cloud.status().ToString();
    EXPECT_EQ(cloud->width, 640u);
    EXPECT_EQ(cloud->height, 480u);
    std::size_t valid = 0;
    for (const auto& p : cloud->points) valid += p.allFinite() ? 1 : 0;
    EXPECT_EQ(valid, 640u * 480u - 22199u);  // the recording's README
  }
  EXPECT_EQ(daemon.Health(), "SERVING");
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

// The reply's profile: every stage present, non-negative, consistent with the coarse timing, and
// all of them together no more than the call's total; `--profile` prints them.
TEST_F(SceneDaemonTest, TheProfilesStagesAreNonNegativeAndSumToAtMostTheTotal) {
  Daemon daemon(dir_.path(), kConfig);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  TeachSample(*stub);

  v1::ClassifySceneResponse r;
  grpc::Status status = ClassifyScene(*stub, ReadFile(kFrame), &r, /*include_cloud=*/true);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_TRUE(r.has_profile());
  ASSERT_GT(r.objects_size(), 0);
  const v1::SceneProfile& p = r.profile();
  const std::vector<std::pair<const char*, double>> stages = {
      {"capture", p.capture_ms()},
      {"decode", p.decode_ms()},
      {"segment_voxel_grid", p.segment_voxel_grid_ms()},
      {"segment_support", p.segment_support_ms()},
      {"segment_clusters", p.segment_clusters_ms()},
      {"segment_merge", p.segment_merge_ms()},
      {"segment_objects", p.segment_objects_ms()},
      {"describe_preprocess", p.describe_preprocess_ms()},
      {"describe_features", p.describe_features_ms()},
      {"classify", p.classify_ms()},
      {"review", p.review_ms()},
      {"encode_cloud", p.encode_cloud_ms()}};
  double sum = 0;
  for (const auto& [name, ms] : stages) {
    EXPECT_GE(ms, 0.0) << name;
    sum += ms;
  }
  EXPECT_LE(sum, p.total_ms());
  EXPECT_EQ(p.total_ms(), r.timing().total_ms());
  EXPECT_EQ(p.decode_ms(), r.timing().decode_ms());
  EXPECT_EQ(p.classify_ms(), r.timing().classify_ms());
  EXPECT_EQ(p.capture_ms(), 0.0);  // an upload
  // A 640x480 frame with objects on a table: the grid, the plane and the clusters took time, and
  // the segmentation's stages lie inside its own time, the describe stages inside describe's.
  EXPECT_GT(p.segment_voxel_grid_ms(), 0.0);
  EXPECT_GT(p.segment_support_ms(), 0.0);
  EXPECT_GT(p.segment_clusters_ms(), 0.0);
  EXPECT_GT(p.describe_features_ms(), 0.0);
  EXPECT_GT(p.encode_cloud_ms(), 0.0);  // include_cloud
  EXPECT_LE(p.segment_voxel_grid_ms() + p.segment_support_ms() + p.segment_clusters_ms() +
                p.segment_merge_ms() + p.segment_objects_ms(),
            r.timing().segment_ms());
  EXPECT_LE(p.describe_preprocess_ms() + p.describe_features_ms(), r.timing().describe_ms());

  CommandResult text = daemon.Cli({"classify", "--scene", kFrame, "--profile"});
  EXPECT_EQ(text.exit_code, 0) << text.err;
  for (const char* line : {"profile (ms):", "segment.clusters", "describe.features", "total"})
    EXPECT_NE(text.out.find(line), std::string::npos) << line << " in " << text.out;
  CommandResult json_out = daemon.Cli({"--json", "classify", "--scene", kFrame, "--profile"});
  ASSERT_EQ(json_out.exit_code, 0) << json_out.err;
  const json j = json::parse(json_out.out);
  ASSERT_TRUE(j.contains("profile_ms")) << json_out.out;
  EXPECT_EQ(j["profile_ms"].size(), stages.size() + 1);  // and the total
  for (const auto& [name, ms] : j["profile_ms"].items()) EXPECT_GE(ms.get<double>(), 0.0) << name;
  // Without --scene the flag is a usage error.
  EXPECT_NE(daemon.Cli({"classify", kFrame, "--profile"}).exit_code, 0);
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

}  // namespace
}  // namespace affordance::testing
