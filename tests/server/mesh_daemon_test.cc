// `affordance teach --label L model.obj` against the real affordanced over loopback: every
// rendered view is stored with its provenance (mesh name, content hash, view pose), which `show`
// reports and which survives a restart; forget by mesh forgets all its views; bad meshes get a
// clear error and the daemon keeps serving.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "daemon_process.h"

namespace affordance::testing {
namespace {

const std::string kMesh = std::string(TEST_DATA_DIR) + "/mesh/box_quads.obj";

std::unique_ptr<grpc::ClientContext> Context() {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  return context;
}

// The reference content hash: FNV-1a 64 of the file's bytes.
std::string Fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

class MeshDaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<Daemon>(dir_.path(), "log_level: info\n");
    daemon_->Start();
    ASSERT_TRUE(daemon_->WaitServing()) << daemon_->log();
  }
  v1::InstanceSummary Show(std::int64_t id) {
    v1::GetInstanceRequest request;
    request.set_id(id);
    v1::GetInstanceResponse response;
    EXPECT_TRUE(daemon_->Stub()->GetInstance(Context().get(), request, &response).ok());
    return response.instance();
  }
  TempDir dir_;
  std::unique_ptr<Daemon> daemon_;
};

TEST_F(MeshDaemonTest, TeachAMeshStoresItsViewsWithProvenanceThatSurvivesARestart) {
  const CommandResult taught = daemon_->Cli(
      {"--json", "teach", kMesh, "--label", "box", "--mesh-views", "3", "--force-store"});
  ASSERT_EQ(taught.exit_code, 0) << taught.err;
  const auto answer = nlohmann::json::parse(taught.out);
  EXPECT_EQ(answer["views"], 3);
  const std::vector<std::int64_t> ids = answer["stored"];
  ASSERT_EQ(ids.size(), 3u);
  const std::string source = "mesh:box_quads.obj fnv1a64:" + Fnv1a64(ReadFile(kMesh));
  std::vector<std::string> notes;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const v1::InstanceSummary s = Show(ids[i]);
    EXPECT_EQ(s.name(), "box_quads.obj");
    EXPECT_EQ(s.source(), source);
    EXPECT_EQ(s.note().rfind("view " + std::to_string(i + 1) + " of 3, camera_from_mesh t=(", 0),
              0u)
        << s.note();
    ASSERT_EQ(s.labels_size(), 1);
    EXPECT_EQ(s.labels(0), "box");
    EXPECT_GT(static_cast<long long>(s.points()), 100);
    notes.push_back(s.note());
  }
  EXPECT_NE(notes[0], notes[1]) << "each view has its own pose";
  // `show` prints it.
  const CommandResult shown = daemon_->Cli({"show", std::to_string(ids[0])});
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_NE(shown.out.find(source), std::string::npos) << shown.out;

  ASSERT_EQ(daemon_->Stop(), 0) << daemon_->log();
  daemon_->Start();
  ASSERT_TRUE(daemon_->WaitServing()) << daemon_->log();
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const v1::InstanceSummary s = Show(ids[i]);
    EXPECT_EQ(s.source(), source);
    EXPECT_EQ(s.note(), notes[i]);
  }

  // Forget by mesh forgets all of its views and nothing else.
  const CommandResult other =
      daemon_->Cli({"--json", "teach", std::string(TEST_DATA_DIR) + "/mesh/tetra.off", "--label",
                    "other", "--mesh-views", "2", "--force-store"});
  ASSERT_EQ(other.exit_code, 0) << other.err;
  const CommandResult forgot = daemon_->Cli({"--json", "forget", "--mesh", kMesh});
  ASSERT_EQ(forgot.exit_code, 0) << forgot.err;
  std::vector<std::int64_t> removed = nlohmann::json::parse(forgot.out)["removed"];
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, ids);
  v1::GetStatusResponse status;
  ASSERT_TRUE(daemon_->Stub()->GetStatus(Context().get(), {}, &status).ok());
  EXPECT_EQ(status.instances(), 2);
}

TEST_F(MeshDaemonTest, ImportTeachesTheRenderedViewsOfTheMeshesInAManifest) {
  const std::string manifest = dir_.File("meshes.csv");
  WriteFile(manifest, "file,label\n" + kMesh + ",box\n");
  const CommandResult imported = daemon_->Cli({"--json", "import", manifest});
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_EQ(nlohmann::json::parse(imported.out)["taught_count"], 1);
  v1::GetStatusResponse status;
  ASSERT_TRUE(daemon_->Stub()->GetStatus(Context().get(), {}, &status).ok());
  EXPECT_GT(status.instances(), 1) << "several rendered views stored";
}

TEST_F(MeshDaemonTest, BadMeshesGetAClearErrorAndTheDaemonKeepsServing) {
  const std::string dir = std::string(TEST_DATA_DIR) + "/mesh/";
  const struct {
    const char* file;
    const char* says;
  } bad[] = {{"bad_nan_vertex.obj", "not finite"},
             {"bad_millimetres.obj", "scale 0.001"},
             {"bad_huge_count.ply", "exceed"},
             {"bad_truncated.ply", "cannot read mesh"}};
  for (const auto& b : bad) {
    const CommandResult r = daemon_->Cli({"teach", dir + b.file, "--label", "box"});
    EXPECT_EQ(r.exit_code, 3) << b.file << ": " << r.err;
    EXPECT_NE(r.err.find(b.says), std::string::npos) << b.file << ": " << r.err;
  }
  // The millimetre model loads with the scale its error names.
  const CommandResult scaled =
      daemon_->Cli({"teach", dir + "bad_millimetres.obj", "--label", "box", "--scale", "0.001",
                    "--mesh-views", "2", "--force-store"});
  EXPECT_EQ(scaled.exit_code, 0) << scaled.err;
  EXPECT_EQ(daemon_->Health(), "SERVING");
}

}  // namespace
}  // namespace affordance::testing
