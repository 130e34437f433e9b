// Integration tests: the real affordanced and affordance binaries over loopback gRPC.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

#include "config/manifest.h"
#include "core/eval/evaluation.h"
#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"
#include "daemon_process.h"
#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"

namespace affordance::testing {
namespace {

using nlohmann::json;

const char* kNoSeedConfig = "log_level: info\nseed_manifest: ''\n";

std::string SeededConfig() {
  return "log_level: info\nseed_manifest: " + SampleDir() + "/manifest.csv\n";
}

std::vector<config::ManifestEntry> Manifest(const std::string& name) {
  auto entries = config::ReadManifestFile(SampleDir() + "/" + name);
  EXPECT_TRUE(entries.ok()) << entries.status().message();
  return entries.ok() ? *entries : std::vector<config::ManifestEntry>{};
}

std::unique_ptr<grpc::ClientContext> Context(int seconds = 120) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return context;
}

grpc::Status Teach(v1::Affordance::Stub& stub, const std::string& bytes,
                   const std::vector<std::string>& labels, v1::TeachResponse* response,
                   bool force_store = true) {
  v1::TeachRequest request;
  request.mutable_cloud()->set_file(bytes);
  for (const auto& l : labels) request.add_labels(l);
  request.set_force_store(force_store);
  return stub.Teach(Context().get(), request, response);
}

grpc::Status Classify(v1::Affordance::Stub& stub, const std::string& bytes,
                      v1::ClassifyResponse* response) {
  v1::ClassifyRequest request;
  request.mutable_cloud()->set_file(bytes);
  return stub.Classify(Context().get(), request, response);
}

std::int64_t CountInstances(v1::Affordance::Stub& stub) {
  v1::GetStatusResponse status;
  EXPECT_TRUE(stub.GetStatus(Context().get(), {}, &status).ok());
  return status.instances();
}

class DaemonTest : public ::testing::Test {
 protected:
  TempDir dir_;
};

TEST_F(DaemonTest, TeachClassifyRestartGivesIdenticalAnswersAndSigtermExitsZero) {
  Daemon daemon(dir_.path(), kNoSeedConfig);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();

  // Empty knowledge base: classification is refused, not guessed.
  v1::ClassifyResponse empty;
  const auto train = Manifest("manifest.csv");
  ASSERT_FALSE(train.empty());
  EXPECT_EQ(Classify(*stub, ReadFile(train[0].file), &empty).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);

  std::map<std::int64_t, std::string> taught;  // id -> file
  for (const auto& entry : train) {
    v1::TeachResponse response;
    ASSERT_TRUE(Teach(*stub, ReadFile(entry.file), entry.labels, &response).ok());
    EXPECT_TRUE(response.stored());
    EXPECT_GT(response.id(), 0);
    taught[response.id()] = entry.file;
  }
  EXPECT_EQ(CountInstances(*stub), static_cast<std::int64_t>(train.size()));

  // Ground truth: a taught cloud's nearest instance is itself, with similarity 1 (ICP of a cloud
  // onto itself has zero error) and its own label first.
  for (const auto& [id, file] : taught) {
    v1::ClassifyResponse r;
    ASSERT_TRUE(Classify(*stub, ReadFile(file), &r).ok());
    ASSERT_GT(r.nearest_size(), 0);
    EXPECT_EQ(r.nearest(0).id(), id) << file;
    EXPECT_NEAR(r.nearest(0).similarity(), 1.0, 1e-6) << file;
    EXPECT_GT(r.input_points(), r.preprocessed_points());
    EXPECT_GE(r.timing().total_ms(), r.timing().classify_ms());
  }

  // Held-out objects get a ranked answer drawn from the taught labels.
  std::vector<std::string> before;
  for (const auto& entry : Manifest("heldout.csv")) {
    v1::ClassifyResponse r;
    ASSERT_TRUE(Classify(*stub, ReadFile(entry.file), &r).ok());
    ASSERT_GT(r.labels_size(), 0);
    for (int i = 1; i < r.labels_size(); ++i) {
      EXPECT_GE(r.labels(i - 1).score(), r.labels(i).score());
    }
    EXPECT_TRUE(r.labels(0).label() == "box" || r.labels(0).label() == "cylinder");
    for (const auto& n : r.nearest()) EXPECT_TRUE(taught.count(n.id()));
    before.push_back(Answer(r));
  }

  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();

  // The restarted daemon answers from the stored knowledge base exactly as before.
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  stub = daemon.Stub();
  EXPECT_EQ(CountInstances(*stub), static_cast<std::int64_t>(train.size()));
  std::vector<std::string> after;
  for (const auto& entry : Manifest("heldout.csv")) {
    v1::ClassifyResponse r;
    ASSERT_TRUE(Classify(*stub, ReadFile(entry.file), &r).ok());
    after.push_back(Answer(r));
  }
  EXPECT_EQ(before, after);

  // Forget one by id, then a whole label.
  v1::ForgetRequest forget;
  forget.set_id(taught.begin()->first);
  v1::ForgetResponse forgotten;
  ASSERT_TRUE(stub->Forget(Context().get(), forget, &forgotten).ok());
  EXPECT_EQ(forgotten.removed_size(), 1);
  EXPECT_EQ(stub->Forget(Context().get(), forget, &forgotten).error_code(),
            grpc::StatusCode::NOT_FOUND);
  forget.set_label("cylinder");
  ASSERT_TRUE(stub->Forget(Context().get(), forget, &forgotten).ok());
  v1::ListInstancesRequest list;
  v1::ListInstancesResponse listed;
  ASSERT_TRUE(stub->ListInstances(Context().get(), list, &listed).ok());
  for (const auto& s : listed.instances()) {
    EXPECT_NE(s.id(), taught.begin()->first);
    for (const auto& l : s.labels()) EXPECT_NE(l, "cylinder");
  }
  EXPECT_EQ(listed.total(), CountInstances(*stub));
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

TEST_F(DaemonTest, CliDrivesASeededDaemon) {
  Daemon daemon(dir_.path(), SeededConfig());
  EXPECT_EQ(daemon.Cli({"health"}).exit_code, 4);  // nobody listening yet
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const auto seeds = Manifest("manifest.csv");
  std::map<std::string, int> expected_counts;
  for (const auto& e : seeds) {
    for (const auto& l : e.labels) ++expected_counts[l];
  }

  CommandResult health = daemon.Cli({"health"});
  EXPECT_EQ(health.exit_code, 0) << health.out << health.err << daemon.log();
  EXPECT_NE(health.out.find("SERVING"), std::string::npos);

  CommandResult status = daemon.Cli({"--json", "status"});
  ASSERT_EQ(status.exit_code, 0) << status.err;
  json s = json::parse(status.out);
  EXPECT_EQ(s["instance_count"].get<int>(), static_cast<int>(seeds.size()));
  for (const auto& [label, count] : expected_counts) EXPECT_EQ(s["label_counts"][label], count);

  // classify --json: one result per file, a failing file carries an error instead.
  const auto heldout = Manifest("heldout.csv");
  CommandResult classify =
      daemon.Cli({"--json", "classify", heldout[0].file, dir_.File("missing.pcd")});
  EXPECT_EQ(classify.exit_code, 5);
  json c = json::parse(classify.out);
  ASSERT_EQ(c["results"].size(), 2u);
  EXPECT_EQ(c["results"][0]["file"], heldout[0].file);
  ASSERT_FALSE(c["results"][0]["labels"].empty());
  EXPECT_TRUE(c["results"][0]["labels"][0].contains("score"));
  ASSERT_FALSE(c["results"][0]["nearest"].empty());
  EXPECT_TRUE(c["results"][0]["nearest"][0].contains("similarity"));
  EXPECT_EQ(c["results"][1]["error"]["code"], "NOT_FOUND");

  CommandResult teach = daemon.Cli({"--json", "teach", heldout[1].file, "--label", "box", "--label",
                                    "graspable", "--force-store", "--name", "h1"});
  ASSERT_EQ(teach.exit_code, 0) << teach.err;
  json t = json::parse(teach.out);
  EXPECT_TRUE(t["stored"].get<bool>());
  const auto new_id = t["id"].get<std::int64_t>();

  CommandResult list = daemon.Cli({"--json", "list", "--label", "graspable", "--all"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  json l = json::parse(list.out);
  ASSERT_EQ(l["instances"].size(), 1u);
  EXPECT_EQ(l["instances"][0]["id"], new_id);
  EXPECT_EQ(l["instances"][0]["labels"], json({"box", "graspable"}));

  // Paging through --all yields every instance once.
  CommandResult all = daemon.Cli({"--json", "list", "--all", "--page-size", "3"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(json::parse(all.out)["instances"].size(), seeds.size() + 1);

  EXPECT_EQ(daemon.Cli({"show", std::to_string(new_id)}).exit_code, 0);
  EXPECT_EQ(daemon.Cli({"show", "987654"}).exit_code, 5);
  EXPECT_EQ(daemon.Cli({"forget", "--label", "no-such-label"}).exit_code, 5);
  EXPECT_EQ(daemon.Cli({"teach", heldout[1].file}).exit_code, 2);    // --label missing
  EXPECT_EQ(daemon.Cli({"classify", "--bogus", "x"}).exit_code, 2);  // unknown option
  WriteFile(dir_.File("garbage.pcd"), "VERSION 0.7\nFIELDS x y z\nnonsense\n");
  EXPECT_EQ(daemon.Cli({"classify", dir_.File("garbage.pcd")}).exit_code, 3);

  // export writes the stored clouds and a manifest that import accepts.
  CommandResult exported = daemon.Cli({"export", dir_.File("export")});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  auto exported_manifest = config::ReadManifestFile(dir_.File("export/manifest.csv"));
  ASSERT_TRUE(exported_manifest.ok());
  EXPECT_EQ(exported_manifest->size(), seeds.size() + 1);
  CommandResult forget = daemon.Cli({"--json", "forget", "--label", "graspable"});
  ASSERT_EQ(forget.exit_code, 0) << forget.err;
  CommandResult imported =
      daemon.Cli({"--json", "import", dir_.File("export/manifest.csv"), "--force-store"});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_EQ(json::parse(imported.out)["stored_count"].get<std::size_t>(), seeds.size() + 1);

  CommandResult backup = daemon.Cli({"--json", "backup"});
  EXPECT_EQ(backup.exit_code, 0) << backup.err;
  const std::string backup_path = nlohmann::json::parse(backup.out)["path"];
  EXPECT_EQ(std::filesystem::path(backup_path).parent_path().filename(), "backups");
  EXPECT_GT(std::filesystem::file_size(backup_path), 0u);
  EXPECT_EQ(daemon.Cli({"backup", dir_.File("backup.db")}).exit_code, 2);  // no path: usage

  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
  EXPECT_EQ(daemon.Cli({"--timeout", "2", "health"}).exit_code, 4);
}

TEST_F(DaemonTest, BadUploadsGetTheirCodesAndLeaveTheKnowledgeBaseUnchanged) {
  Daemon daemon(dir_.path(), SeededConfig() + "limits:\n  max_cloud_bytes: 1048576\n");
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  v1::ListInstancesResponse before, after;
  ASSERT_TRUE(stub->ListInstances(Context().get(), {}, &before).ok());
  const std::string good = ReadFile(Manifest("heldout.csv")[0].file);

  struct Case {
    const char* what;
    std::string bytes;
    grpc::StatusCode code;
  };
  const std::string header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
      "COUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n";
  const std::vector<Case> cases = {
      {"malformed", "VERSION 0.7\nFIELDS x y z\nWIDTH banana\n",
       grpc::StatusCode::INVALID_ARGUMENT},
      {"empty", "", grpc::StatusCode::INVALID_ARGUMENT},
      {"all-NaN", header + "nan nan nan\nnan nan nan\nnan nan nan\n",
       grpc::StatusCode::INVALID_ARGUMENT},
      {"truncated", good.substr(0, good.size() / 2), grpc::StatusCode::INVALID_ARGUMENT},
      {"oversize (handler)", std::string(1048576 + 1000, 'x'),
       grpc::StatusCode::RESOURCE_EXHAUSTED},
      {"oversize (transport)", std::string(3u << 20, 'x'), grpc::StatusCode::RESOURCE_EXHAUSTED},
  };
  for (const Case& c : cases) {
    v1::ClassifyResponse classified;
    EXPECT_EQ(Classify(*stub, c.bytes, &classified).error_code(), c.code) << c.what;
    v1::TeachResponse taught;
    EXPECT_EQ(Teach(*stub, c.bytes, {"box"}, &taught).error_code(), c.code) << c.what;
  }

  // Raw float arrays: all-NaN and a width/height that does not match the data.
  v1::ClassifyRequest raw;
  for (int i = 0; i < 30; ++i) raw.mutable_cloud()->mutable_raw()->add_xyz(std::nanf(""));
  raw.mutable_cloud()->mutable_raw()->set_width(10);
  v1::ClassifyResponse r;
  EXPECT_EQ(stub->Classify(Context().get(), raw, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  raw.mutable_cloud()->mutable_raw()->set_width(11);
  EXPECT_EQ(stub->Classify(Context().get(), raw, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  v1::ClassifyRequest none;
  EXPECT_EQ(stub->Classify(Context().get(), none, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  v1::ClassifyRequest bad_option;
  bad_option.mutable_cloud()->set_file(good);
  bad_option.mutable_options()->set_similarity("telepathy");
  EXPECT_EQ(stub->Classify(Context().get(), bad_option, &r).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  v1::TeachResponse taught;
  EXPECT_EQ(Teach(*stub, good, {}, &taught).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Teach(*stub, good, {"has space"}, &taught).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  v1::GetInstanceRequest get;
  get.set_id(424242);
  v1::GetInstanceResponse got;
  EXPECT_EQ(stub->GetInstance(Context().get(), get, &got).error_code(),
            grpc::StatusCode::NOT_FOUND);
  v1::ForgetRequest forget;
  forget.set_id(424242);
  v1::ForgetResponse forgotten;
  EXPECT_EQ(stub->Forget(Context().get(), forget, &forgotten).error_code(),
            grpc::StatusCode::NOT_FOUND);
  v1::ListInstancesRequest bad_token;
  bad_token.set_page_token("abc");
  v1::ListInstancesResponse listed;
  EXPECT_EQ(stub->ListInstances(Context().get(), bad_token, &listed).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  // A deadline far too short for the work is honoured.
  v1::ClassifyRequest hurried;
  hurried.mutable_cloud()->set_file(good);
  grpc::ClientContext short_context;
  short_context.set_deadline(std::chrono::system_clock::now() + std::chrono::microseconds(100));
  EXPECT_EQ(stub->Classify(&short_context, hurried, &r).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);

  EXPECT_EQ(daemon.Health(), "SERVING");
  ASSERT_TRUE(stub->ListInstances(Context().get(), {}, &after).ok());
  EXPECT_EQ(before.SerializeAsString(), after.SerializeAsString());
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

TEST_F(DaemonTest, KinectSizedFramesPassWithDefaultLimits) {
  // One raw 640x480 Kinect frame of the mOSD set, in the repository (tests/data/osd_scene).
  const std::string frame = std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd";
  auto cloud = core::ReadCloudFile(frame);
  ASSERT_TRUE(cloud.ok()) << cloud.status().message();
  ASSERT_EQ(cloud->width * cloud->height, 640u * 480u);
  const std::string binary = core::WritePcd(*cloud, core::PcdEncoding::kBinary);
  // ascii with fixed decimals (invalid pixels as nan): 11-15 MB for a 640x480 XYZRGB frame.
  std::string ascii =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\n"
      "COUNT 1 1 1 1\nWIDTH 640\nHEIGHT 480\nVIEWPOINT 0 0 0 1 0 0 0\n"
      "POINTS 307200\nDATA ascii\n";
  char line[128];
  for (std::size_t i = 0; i < cloud->points.size(); ++i) {
    const core::Point& p = cloud->points[i];
    const unsigned rgb = cloud->rgb.empty() ? 0u : cloud->rgb[i];
    std::snprintf(line, sizeof line, "%.10f %.10f %.10f %u\n", p.x(), p.y(), p.z(), rgb);
    ascii += line;
  }
  ASSERT_GT(binary.size(), 4u << 20);  // above gRPC's default 4 MiB receive limit
  ASSERT_GT(ascii.size(), 8u << 20);   // twice gRPC's default limit

  Daemon daemon(dir_.path(), SeededConfig());
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  for (const std::string* bytes : std::vector<const std::string*>{&binary, &ascii}) {
    v1::ClassifyResponse r;
    const grpc::Status status = Classify(*stub, *bytes, &r);
    ASSERT_TRUE(status.ok()) << status.error_message();
    EXPECT_EQ(r.input_points(), 640u * 480u);
    EXPECT_GT(r.labels_size(), 0);
  }
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

TEST_F(DaemonTest, HealthIsNotServingWhileSeedingThenServing) {
  // A seed manifest long enough to watch (the sample objects, ten times over: seconds in a
  // release build, a minute or more under ASan, hence the generous bound below).
  constexpr int kRepeats = 10;
  std::string manifest = "file,label\n";
  for (int i = 0; i < kRepeats; ++i) {
    for (const auto& e : Manifest("manifest.csv")) manifest += e.file + "," + e.labels[0] + "\n";
  }
  WriteFile(dir_.File("long.csv"), manifest);
  Daemon daemon(dir_.path(), "seed_manifest: " + dir_.File("long.csv") + "\n");
  daemon.Start();
  std::vector<std::string> seen;
  grpc::StatusCode while_loading = grpc::StatusCode::OK;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(400);
  while (std::chrono::steady_clock::now() < end) {
    const std::string h = daemon.Health();
    if (seen.empty() || seen.back() != h) seen.push_back(h);
    if (h == "SERVING") break;
    if (h == "NOT_SERVING" && while_loading == grpc::StatusCode::OK) {
      v1::ListInstancesResponse listed;
      while_loading = daemon.Stub()->ListInstances(Context().get(), {}, &listed).error_code();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), "SERVING") << daemon.log();
  EXPECT_NE(std::find(seen.begin(), seen.end(), "NOT_SERVING"), seen.end())
      << "never observed NOT_SERVING before SERVING";
  // Calls are refused while loading (the seeding takes seconds); afterwards all seeds are there.
  EXPECT_EQ(while_loading, grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(CountInstances(*daemon.Stub()), kRepeats * 8);
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

TEST_F(DaemonTest, ReflectionListsTheService) {
  Daemon daemon(dir_.path(), kNoSeedConfig);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = grpc::reflection::v1alpha::ServerReflection::NewStub(daemon.Channel());
  auto context = Context(10);
  auto stream = stub->ServerReflectionInfo(context.get());
  grpc::reflection::v1alpha::ServerReflectionRequest request;
  request.set_list_services("");
  ASSERT_TRUE(stream->Write(request));
  stream->WritesDone();
  grpc::reflection::v1alpha::ServerReflectionResponse response;
  std::vector<std::string> services;
  while (stream->Read(&response)) {
    for (const auto& s : response.list_services_response().service()) {
      services.push_back(s.name());
    }
  }
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_NE(std::find(services.begin(), services.end(), "affordance.v1.Affordance"),
            services.end());
  EXPECT_NE(std::find(services.begin(), services.end(), "grpc.health.v1.Health"), services.end());
  EXPECT_EQ(daemon.Stop(), 0) << daemon.log();
}

TEST_F(DaemonTest, SecondDaemonOnTheSamePortFailsClearly) {
  Daemon first(dir_.path(), kNoSeedConfig);
  first.Start();
  ASSERT_TRUE(first.WaitServing()) << first.log();
  TempDir other_dir;
  Daemon clash(other_dir.path(), kNoSeedConfig);
  clash.set_port(first.port());
  clash.Start();
  EXPECT_EQ(clash.WaitExit(std::chrono::seconds(30)), 1);
  EXPECT_NE(clash.log().find("cannot listen"), std::string::npos) << clash.log();
  EXPECT_EQ(first.Health(), "SERVING");
  EXPECT_EQ(first.Stop(), 0) << first.log();
}

TEST_F(DaemonTest, CheckConfigValidates) {
  // --check-config validates the file (and flags) and exits without serving.
  Daemon checker_good(dir_.path(), "learner:\n  k: 3\n");
  checker_good.Start({"--check-config"});
  EXPECT_EQ(checker_good.WaitExit(std::chrono::seconds(30)), 0);
  Daemon checker_bad(dir_.path(), "learner:\n  kk: 3\n");
  checker_bad.Start({"--check-config"});
  EXPECT_EQ(checker_bad.WaitExit(std::chrono::seconds(30)), 1);
  EXPECT_NE(checker_bad.log().find("learner.kk"), std::string::npos) << checker_bad.log();
}

}  // namespace
}  // namespace affordance::testing

namespace affordance::testing {
namespace {

// The daemon answers what `affordance eval` computes on the same split: the same labels and
// scores as the core pipeline taught with the same instances (default configuration, k-NN keeps
// them all, so teaching order does not matter), and the same confusion as the eval command.
TEST_F(DaemonTest, AnswersMatchAffordanceEvalOnTheSameSplit) {
  Daemon daemon(dir_.path(), kNoSeedConfig);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  for (const auto& entry : Manifest("manifest.csv")) {
    v1::TeachResponse response;
    ASSERT_TRUE(Teach(*stub, ReadFile(entry.file), entry.labels, &response).ok());
  }

  core::EvalOptions options;  // eval's defaults = the daemon's defaults
  const auto train = core::ReadManifest(SampleDir() + "/manifest.csv");
  const auto test = core::ReadManifest(SampleDir() + "/heldout.csv");
  ASSERT_TRUE(train.ok() && test.ok());
  core::Learner learner(options.learner);
  for (const core::Sample& s : core::DescribeAll(*train, options, nullptr))
    ASSERT_TRUE(learner.Teach(s.representation, s.labels).ok());
  std::map<std::string, std::map<std::string, int>> confusion;
  for (const core::Sample& s : core::DescribeAll(*test, options, nullptr)) {
    const auto expected = learner.Classify(s.representation);
    ASSERT_TRUE(expected.ok());
    v1::ClassifyResponse got;
    ASSERT_TRUE(Classify(*stub, ReadFile(s.path), &got).ok()) << s.path;
    ASSERT_EQ(got.labels_size(), static_cast<int>(expected->labels.size())) << s.path;
    for (int i = 0; i < got.labels_size(); ++i) {
      EXPECT_EQ(got.labels(i).label(), expected->labels[i].label) << s.path;
      EXPECT_NEAR(got.labels(i).score(), expected->labels[i].score, 1e-9) << s.path;
    }
    ++confusion[core::LabelSetKey(s.labels)][core::LabelSetKey(core::PredictedLabels(*expected))];
  }

  const CommandResult eval = RunCli({"eval", "--train", SampleDir() + "/manifest.csv", "--test",
                                     SampleDir() + "/heldout.csv", "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const auto report = nlohmann::json::parse(eval.out);
  for (const auto& [truth, row] : confusion)
    for (const auto& [predicted, count] : row)
      EXPECT_EQ(report["confusion"][truth][predicted].get<int>(), count)
          << truth << "->" << predicted;
  EXPECT_EQ(daemon.Stop(), 0);
}

}  // namespace
}  // namespace affordance::testing
