// Open-set answers on the real affordanced over loopback: a foreign cloud answers `unknown`, a
// known one its label, teaching `unknown` is refused, and the calibration moves as instances
// are taught and survives a restart. The knowledge base is the 8-object osd_sample seed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "config/manifest.h"
#include "core/io/cloud_reader.h"
#include "daemon_process.h"

namespace affordance::testing {
namespace {

using nlohmann::json;

std::string SeededConfig() {
  return "log_level: info\nseed_manifest: " + SampleDir() + "/manifest.csv\n";
}

// A whole raw Kinect frame (table, two boxes, background) handed over as one object: the
// issue's own example of a cloud the knowledge base holds nothing like.
std::string ForeignFrame() { return std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd"; }

std::vector<config::ManifestEntry> Heldout() {
  auto entries = config::ReadManifestFile(SampleDir() + "/heldout.csv");
  EXPECT_TRUE(entries.ok()) << entries.status().message();
  return entries.ok() ? *entries : std::vector<config::ManifestEntry>{};
}

std::unique_ptr<grpc::ClientContext> Context() {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  return context;
}

v1::ClassifyResponse Classify(v1::Affordance::Stub& stub, const std::string& file) {
  v1::ClassifyRequest request;
  request.mutable_cloud()->set_file(ReadFile(file));
  v1::ClassifyResponse response;
  const grpc::Status status = stub.Classify(Context().get(), request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return response;
}

grpc::Status Teach(v1::Affordance::Stub& stub, const std::string& file, const std::string& label) {
  v1::TeachRequest request;
  request.mutable_cloud()->set_file(ReadFile(file));
  request.add_labels(label);
  request.set_force_store(true);
  v1::TeachResponse response;
  return stub.Teach(Context().get(), request, &response);
}

class OpenSetDaemonTest : public ::testing::Test {
 protected:
  TempDir dir_;
};

TEST_F(OpenSetDaemonTest, ForeignCloudAnswersUnknownKnownOneItsLabel) {
  Daemon daemon(dir_.path(), SeededConfig());
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();

  const v1::ClassifyResponse foreign = Classify(*stub, ForeignFrame());
  EXPECT_EQ(foreign.label(), "unknown");
  EXPECT_TRUE(foreign.calibrated());
  ASSERT_GT(foreign.labels_size(), 0);  // the ranked list keeps its scores
  EXPECT_EQ(foreign.nearest_label(), foreign.labels(0).label());

  for (const config::ManifestEntry& entry : Heldout()) {
    const v1::ClassifyResponse known = Classify(*stub, entry.file);
    EXPECT_EQ(known.label(), entry.labels.front()) << entry.file;
    EXPECT_TRUE(known.calibrated());
    EXPECT_GT(known.confidence(), foreign.confidence()) << entry.file;
    EXPECT_LE(known.confidence(), 1.0);
  }

  // The CLI states it plainly, and --json carries label and confidence.
  const CommandResult text = daemon.Cli({"classify", ForeignFrame()});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("unknown (nearest: " + foreign.nearest_label()), std::string::npos)
      << text.out;
  const CommandResult js = daemon.Cli({"--json", "classify", ForeignFrame()});
  ASSERT_EQ(js.exit_code, 0) << js.err;
  const json doc = json::parse(js.out);
  const json& answer = doc.at("results").at(0);
  EXPECT_EQ(answer.at("label"), "unknown");
  EXPECT_NEAR(answer.at("confidence").get<double>(), foreign.confidence(), 1e-9);
}

TEST_F(OpenSetDaemonTest, TeachingUnknownIsInvalidArgumentAndStoresNothing) {
  Daemon daemon(dir_.path(), SeededConfig());
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  const grpc::Status status = Teach(*stub, ForeignFrame(), "unknown");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("reserved"), std::string::npos) << status.error_message();
  v1::GetStatusResponse after;
  ASSERT_TRUE(stub->GetStatus(Context().get(), {}, &after).ok());
  EXPECT_EQ(after.instances(), 8);
}

TEST_F(OpenSetDaemonTest, ConfidenceMovesWhenTaughtAndSurvivesARestart) {
  Daemon daemon(dir_.path(), SeededConfig());
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const auto heldout = Heldout();
  ASSERT_EQ(heldout.size(), 4u);
  const std::string query = heldout[0].file;
  double before = 0, after = 0;
  {
    auto stub = daemon.Stub();
    before = Classify(*stub, query).confidence();
    // Two more objects of the query's class and one of the other.
    for (std::size_t i = 1; i < heldout.size(); ++i)
      ASSERT_TRUE(Teach(*stub, heldout[i].file, heldout[i].labels.front()).ok());
    after = Classify(*stub, query).confidence();
  }
  EXPECT_NE(before, after);

  ASSERT_EQ(daemon.Stop(), 0) << daemon.log();
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  EXPECT_NE(daemon.log().find("open-set calibration restored (11 instances, 0 probes redone)"),
            std::string::npos)
      << daemon.log();
  EXPECT_DOUBLE_EQ(Classify(*daemon.Stub(), query).confidence(), after);
}

// The review queue on the real daemon through the CLI: uncertain answers are kept within the
// configured bound, survive a restart, are drawn and exported, then taught (with provenance) or
// dropped.
TEST_F(OpenSetDaemonTest, ReviewQueueKeepsTheNewestUncertainAnswersAcrossARestart) {
  Daemon daemon(dir_.path(), SeededConfig() + "review:\n  max_entries: 2\n");
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(Classify(*daemon.Stub(), ForeignFrame()).label(), "unknown");
  const auto listed_ids = [&daemon] {
    const CommandResult listed = daemon.Cli({"--json", "review"});
    EXPECT_EQ(listed.exit_code, 0) << listed.err;
    const json doc = json::parse(listed.out);
    EXPECT_EQ(doc.at("max_entries"), 2);
    std::vector<std::int64_t> ids;
    for (const json& item : doc.at("items")) {
      EXPECT_EQ(item.at("label"), "unknown");
      EXPECT_EQ(item.at("origin"), "classify");
      ids.push_back(item.at("id").get<std::int64_t>());
    }
    return ids;
  };
  EXPECT_EQ(listed_ids(), (std::vector<std::int64_t>{2, 3}));

  ASSERT_EQ(daemon.Stop(), 0) << daemon.log();
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  EXPECT_EQ(listed_ids(), (std::vector<std::int64_t>{2, 3}));

  const std::string picture = dir_.File("review3.png"), exported = dir_.File("review3.pcd");
  const CommandResult shown =
      daemon.Cli({"--json", "review", "3", "--picture", picture, "--export", exported});
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  const json item = json::parse(shown.out);
  auto cloud = core::ReadCloudFile(exported);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->size(), item.at("point_count").get<std::size_t>());
  EXPECT_EQ(ReadFile(picture).substr(1, 3), "PNG");

  const CommandResult taught = daemon.Cli({"--json", "review", "3", "--teach", "table_scene"});
  ASSERT_EQ(taught.exit_code, 0) << taught.err;
  const json teach = json::parse(taught.out);
  ASSERT_TRUE(teach.at("stored").get<bool>());
  const CommandResult show =
      daemon.Cli({"--json", "show", std::to_string(teach.at("id").get<std::int64_t>())});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_EQ(json::parse(show.out).at("source"), "review:3 (classify)");

  EXPECT_EQ(daemon.Cli({"review", "2", "--drop"}).exit_code, 0);
  EXPECT_TRUE(listed_ids().empty());
  EXPECT_EQ(daemon.Cli({"review", "2", "--drop"}).exit_code, 5);   // not found
  EXPECT_EQ(daemon.Cli({"review", "--teach", "x"}).exit_code, 2);  // usage: no ID
}

}  // namespace
}  // namespace affordance::testing
