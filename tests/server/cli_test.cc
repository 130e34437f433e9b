// The `affordance` CLI and `affordanced` as a user meets them, through the real binaries: version
// and help text, the exit code table (the same in --help, README.md and docs/CLI.md), usage
// errors, JSON errors, the daemon address, stdin, ISO 8601 times, forget --dry-run, import
// (headers, rejected manifests, content-hash dedup), --check-config against start-up, and every
// command's JSON against the example documented for it in docs/CLI.md.
#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "client/server_address.h"
#include "daemon_process.h"
#include "json_doc.h"
#include "suite_daemon.h"

namespace affordance::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kRoot = fs::path(TEST_DATA_DIR).parent_path().parent_path().string();

std::string Sample(const std::string& name) { return SampleDir() + "/" + name; }

// One seeded daemon for the whole suite (the sample's 8 objects); tests that change the
// knowledge base use their own labels or files.
class CliTest : public SuiteDaemonTest<CliTest> {
 protected:
  static void SetUpTestSuite() {
    StartSuiteDaemon("seed_manifest: " + Sample("manifest.csv") +
                     "\nmetrics:\n  listen: ''\ncapture:\n  enabled: false\n");
  }
};

// ---------------------------------------------------------------------------------------------
// First contact

TEST(CliVersion, BothProgramsNameVersionRevisionBuildTypeAndLibraries) {
  for (const std::string program : {"affordance", "affordanced"}) {
    const CommandResult r = RunProgram(program, {"--version"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("^" + program + R"( 0\.\d+\.\d+ \(git )")))
        << r.out;
    EXPECT_TRUE(std::regex_search(
        r.out, std::regex(R"(\((git \S+), (Release|Debug|RelWithDebInfo|MinSizeRel|none)\))")))
        << r.out;
    for (const char* library : {"gRPC 1.", "Protobuf ", "PCL 1.", "Eigen 3."}) {
      EXPECT_NE(r.out.find(library), std::string::npos) << program << ": " << r.out;
    }
  }
  EXPECT_NE(RunProgram("affordanced", {"--version"}).out.find("SQLite 3."), std::string::npos);
  EXPECT_NE(RunProgram("affordance", {"--version"}).out.find("cairo 1."), std::string::npos);
}

TEST(CliHelp, EverySubcommandShowsItsExamples) {
  const CommandResult top = RunCli({"--help"});
  ASSERT_EQ(top.exit_code, 0);
  // Subcommand names as CLI11 lists them under "Subcommands:".
  const std::string list = top.out.substr(top.out.find("Subcommands:"));
  std::vector<std::string> subcommands;
  std::istringstream lines(list);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line) && line.rfind("  ", 0) == 0) {
    subcommands.push_back(line.substr(2, line.find(' ', 2) - 2));
  }
  ASSERT_GE(subcommands.size(), 12u) << list;
  for (const std::string& sub : subcommands) {
    const CommandResult help = RunCli({sub, "--help"});
    EXPECT_EQ(help.exit_code, 0) << sub;
    const auto examples = help.out.find("Examples:\n  affordance " + sub);
    EXPECT_NE(examples, std::string::npos) << sub << ":\n" << help.out;
  }
  EXPECT_EQ(RunProgram("affordanced", {"--help"}).out.find("Examples:") == std::string::npos,
            false);
}

// The table printed by --help, line for line in README.md and docs/CLI.md.
TEST(CliHelp, ExitCodeTableIsTheSameInHelpReadmeAndCliDoc) {
  const CommandResult top = RunCli({"--help"});
  const auto at = top.out.find("Exit codes:\n");
  ASSERT_NE(at, std::string::npos) << top.out;
  std::istringstream table(top.out.substr(at + 12));
  std::vector<std::string> rows;
  std::string row;
  while (std::getline(table, row) && !row.empty()) rows.push_back(row);
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[2].substr(0, 10), "  2  usage");
  for (const std::string doc : {"README.md", "docs/CLI.md"}) {
    const std::string text = ReadFile(kRoot + "/" + doc);
    ASSERT_FALSE(text.empty()) << doc;
    for (const std::string& r : rows)
      EXPECT_NE(text.find(r + "\n"), std::string::npos) << doc << ": " << r;
  }
}

TEST(CliServerAddress, HostWithoutPortMeansTheDefaultPort) {
  using client::WithDefaultPort;
  EXPECT_EQ(WithDefaultPort("robot.local"), "robot.local:50051");
  EXPECT_EQ(WithDefaultPort("10.0.0.2:"), "10.0.0.2:50051");
  EXPECT_EQ(WithDefaultPort("10.0.0.2:6000"), "10.0.0.2:6000");
  EXPECT_EQ(WithDefaultPort("::1"), "[::1]:50051");
  EXPECT_EQ(WithDefaultPort("[::1]"), "[::1]:50051");
  EXPECT_EQ(WithDefaultPort("[::1]:7"), "[::1]:7");
  EXPECT_EQ(WithDefaultPort("unix:/run/affordance.sock"), "unix:/run/affordance.sock");
  EXPECT_EQ(WithDefaultPort(""), "127.0.0.1:50051");
}

TEST_F(CliTest, AffordanceServerSetsTheAddressAndServerOverridesIt) {
  ProcessInput env;
  env.env["AFFORDANCE_SERVER"] = daemon_->address();
  const CommandResult by_env = RunProgram("affordance", {"health"}, env);
  EXPECT_EQ(by_env.exit_code, 0) << by_env.err;
  EXPECT_EQ(by_env.out, "SERVING\n");
  // --server wins over the environment: a port nothing listens on is unavailable.
  const CommandResult overridden = RunProgram(
      "affordance",
      {"--server", "127.0.0.1:" + std::to_string(FreeLoopbackPort()), "--timeout", "2", "health"},
      env);
  EXPECT_EQ(overridden.exit_code, 4) << overridden.err;
}

// ---------------------------------------------------------------------------------------------
// Errors and exit codes

TEST(CliUsage, OutOfRangeOptionsAreUsageErrors) {
  const std::vector<std::vector<std::string>> calls = {
      {"classify", "--k", "0", "a.pcd"},
      {"classify", "--kinect", "--frames", "0"},
      {"capture", "--out", "f.pcd", "--frames", "0"},
      {"record", "d", "--frames", "0"},
      {"--timeout", "0", "status"},
      {"list", "--page-size", "0"},
      {"eval", "--train", "m.csv", "--cv", "1"},
      {"eval", "--train", "m.csv", "--k", "0"},
      {"teach", "a.obj", "--label", "l", "--scale", "0"},
      {"teach", "a.obj", "--label", "l", "--mesh-views", "0"},
      {"eval", "--train", "m.csv", "--mesh-views", "1001"},
      {"eval", "--train", "m.csv", "--mesh-scale", "-1"},
      {"eval", "--views", "--train", "m.csv", "--view-max-rotation", "-5"},
      {"eval", "--views", "--train", "m.csv", "--view-max-shift", "-0.01"},
      {"eval", "--sensors", "--train", "m.csv", "--view-angle", "400"},
      {"eval", "--crop-frames", "f.csv", "--crop-margin", "-1"},
  };
  for (const auto& args : calls) {
    const CommandResult r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << " " << args[1] << ": " << r.err;
    EXPECT_NE(r.err.find("must be"), std::string::npos) << r.err;
  }
}

// A name the daemon or eval would not know is refused before anything runs, with the names.
TEST(CliUsage, UnknownSimilarityOrLearnerNamesAreUsageErrorsListingTheChoices) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"classify", "--similarity", "nope", "a.pcd"},
        {"eval", "--train", "m.csv", "--similarity", "nope"},
        {"eval", "--train", "m.csv", "--rerank", "nope"}}) {
    const CommandResult r = RunCli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("primgeom-heuristic"), std::string::npos) << r.err;
  }
  const CommandResult learner = RunCli({"eval", "--train", "m.csv", "--learner", "ib4"});
  EXPECT_EQ(learner.exit_code, 2);
  EXPECT_NE(learner.err.find("ib2"), std::string::npos) << learner.err;
}

TEST(CliUsage, ClassifyWithoutInputSaysSo) {
  const CommandResult r = RunCli({"classify"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no input"), std::string::npos) << r.err;
  EXPECT_EQ(RunCli({"classify", "-", "-"}).exit_code, 2);  // stdin read once only
  EXPECT_EQ(RunCli({"forget"}).exit_code, 2);
}

TEST_F(CliTest, JsonModeErrorsAreJsonOnStdoutAndTextOnStderr) {
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string code;
  };
  const std::vector<Case> cases = {
      {{"--json", "show", "987654"}, 5, "NOT_FOUND"},
      {{"show", "987654", "--json"}, 5, "NOT_FOUND"},
      {{"--json", "classify"}, 2, "USAGE"},
      {{"--json", "classify", "--k", "0", "x.pcd"}, 2, "USAGE"},
      {{"--json", "--timeout", "0.000001", "status"}, 6, "DEADLINE_EXCEEDED"},
      {{"--json", "import", dir_->path()}, 3, "INVALID_ARGUMENT"},
  };
  for (const Case& c : cases) {
    const CommandResult r = Cli(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args[1] << ": " << r.err;
    const json j = json::parse(r.out, nullptr, false);
    ASSERT_TRUE(j.is_object()) << "stdout: " << r.out;
    EXPECT_EQ(j["error"]["code"], c.code) << r.out;
    EXPECT_FALSE(j["error"]["message"].get<std::string>().empty());
    EXPECT_NE(r.err.find("affordance: " + c.code + ": "), std::string::npos) << r.err;
  }
  const CommandResult down = RunCli({"--server", "127.0.0.1:" + std::to_string(FreeLoopbackPort()),
                                     "--timeout", "2", "--json", "health"});
  EXPECT_EQ(down.exit_code, 4);
  EXPECT_EQ(json::parse(down.out, nullptr, false)["error"]["code"], "UNAVAILABLE") << down.out;
}

// ---------------------------------------------------------------------------------------------
// Answers

TEST_F(CliTest, StdinIsAnInputForClassifyAndTeach) {
  const std::string file = Sample("learn9_obj1.pcd");
  const json from_file = JsonOf(Cli({"--json", "classify", file}));
  ProcessInput input;
  input.stdin_path = file;
  const CommandResult piped =
      RunProgram("affordance", {"--server", daemon_->address(), "--json", "classify", "-"}, input);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  const json from_stdin = JsonOf(piped);
  EXPECT_EQ(from_stdin["results"][0]["file"], "-");
  EXPECT_EQ(from_stdin["results"][0]["labels"], from_file["results"][0]["labels"]);
  EXPECT_EQ(from_stdin["results"][0]["nearest"], from_file["results"][0]["nearest"]);

  const CommandResult taught = RunProgram("affordance",
                                          {"--server", daemon_->address(), "--json", "teach", "-",
                                           "--label", "from_stdin", "--force-store"},
                                          input);
  ASSERT_EQ(taught.exit_code, 0) << taught.err;
  const auto id = JsonOf(taught)["id"].get<std::int64_t>();
  const json shown = JsonOf(Cli({"--json", "show", std::to_string(id)}));
  EXPECT_EQ(shown["labels"], json({"from_stdin"}));
  EXPECT_EQ(Cli({"forget", "--id", std::to_string(id)}).exit_code, 0);
}

TEST_F(CliTest, ShowPrintsIso8601TimesOfTheSameInstant) {
  const json shown = JsonOf(Cli({"--json", "show", "1"}));
  const std::string iso = shown["created"];
  std::smatch m;
  ASSERT_TRUE(std::regex_match(
      iso, m, std::regex(R"((\d{4})-(\d\d)-(\d\d)T(\d\d):(\d\d):(\d\d)\.(\d{3})Z)")))
      << iso;
  std::tm utc{};
  utc.tm_year = std::stoi(m[1]) - 1900;
  utc.tm_mon = std::stoi(m[2]) - 1;
  utc.tm_mday = std::stoi(m[3]);
  utc.tm_hour = std::stoi(m[4]);
  utc.tm_min = std::stoi(m[5]);
  utc.tm_sec = std::stoi(m[6]);
  EXPECT_EQ(static_cast<std::int64_t>(timegm(&utc)) * 1000 + std::stoi(m[7]),
            shown["created_unix_ms"].get<std::int64_t>());
  const CommandResult text = Cli({"show", "1"});
  EXPECT_NE(text.out.find("  created: " + iso + "\n"), std::string::npos) << text.out;
}

TEST_F(CliTest, ForgetDryRunNamesWhatForgetWouldRemoveAndRemovesNothing) {
  const json boxes = JsonOf(Cli({"--json", "list", "--label", "box", "--all"}));
  std::vector<std::int64_t> ids;
  for (const json& i : boxes["instances"]) ids.push_back(i["id"].get<std::int64_t>());
  ASSERT_FALSE(ids.empty());
  const CommandResult dry = Cli({"--json", "forget", "--label", "box", "--dry-run"});
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_EQ(JsonOf(dry)["removed"].get<std::vector<std::int64_t>>(), ids);
  EXPECT_TRUE(JsonOf(dry)["dry_run"].get<bool>());
  EXPECT_EQ(JsonOf(Cli({"--json", "list", "--label", "box", "--all"}))["instances"].size(),
            ids.size());
  EXPECT_EQ(Cli({"forget", "--id", "987654", "--dry-run"}).exit_code, 5);
  EXPECT_EQ(Cli({"forget", "--label", "no-such-label", "--dry-run"}).exit_code, 5);
}

TEST_F(CliTest, ImportRejectsDirectoriesAndManifestsWithoutEntries) {
  const CommandResult directory = Cli({"import", SampleDir()});
  EXPECT_EQ(directory.exit_code, 3);
  EXPECT_NE(directory.err.find("is a directory"), std::string::npos) << directory.err;
  WriteFile(dir_->File("header_only.csv"), "file,label\n");
  const CommandResult header_only = Cli({"import", dir_->File("header_only.csv")});
  EXPECT_EQ(header_only.exit_code, 3);
  EXPECT_NE(header_only.err.find("no entries"), std::string::npos) << header_only.err;
  EXPECT_EQ(Cli({"import", dir_->File("absent.csv")}).exit_code, 5);
}

TEST_F(CliTest, ImportRecognisesAPathAffordanceHeaderAndSkipsKnownContent) {
  // Copies under new names: the content (hash) is that of two seeded objects.
  fs::copy_file(Sample("learn8_obj2.pcd"), dir_->File("renamed_a.pcd"));
  fs::copy_file(Sample("learn44_obj3.pcd"), dir_->File("renamed_b.pcd"));
  WriteFile(dir_->File("paths.csv"),
            "path,affordance\nrenamed_a.pcd,imported_box\nrenamed_b.pcd,imported_cyl\n");
  const json first = JsonOf(Cli({"--json", "import", dir_->File("paths.csv")}));
  EXPECT_EQ(first["failed"].size(), 0u) << first.dump();
  EXPECT_EQ(first["taught_count"], 0);
  EXPECT_EQ(first["duplicate_count"], 2);
  std::set<std::int64_t> seeded_ids;
  const json all = JsonOf(Cli({"--json", "list", "--all"}));
  for (const json& i : all["instances"]) {
    if (i["name"] == "learn8_obj2.pcd" || i["name"] == "learn44_obj3.pcd")
      seeded_ids.insert(i["id"].get<std::int64_t>());
  }
  for (const json& d : first["duplicates"])
    EXPECT_TRUE(seeded_ids.count(d["duplicate_of"].get<std::int64_t>())) << d;

  const json again =
      JsonOf(Cli({"--json", "import", dir_->File("paths.csv"), "--allow-duplicates"}));
  EXPECT_EQ(again["taught_count"], 2) << again.dump();
  EXPECT_EQ(again["duplicate_count"], 0);
  const json listed = JsonOf(Cli({"--json", "list", "--label", "imported_box"}));
  ASSERT_EQ(listed["instances"].size(), 1u);
  const json& instance = listed["instances"][0];
  EXPECT_EQ(instance["name"], "renamed_a.pcd");
  EXPECT_EQ(instance["source"], "import:" + dir_->File("paths.csv"));
  EXPECT_EQ(instance["content_sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(JsonOf(Cli({"--json", "forget", "--label", "imported_box"}))["removed"].size(), 1u);
  EXPECT_EQ(JsonOf(Cli({"--json", "forget", "--label", "imported_cyl"}))["removed"].size(), 1u);
}

// The suite's daemon has capture disabled: the answer says so and what to do instead.
TEST_F(CliTest, KinectCommandsWithCaptureDisabledSayWhatToDo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"classify", "--kinect"}, {"capture", "--out", "f.pcd"}}) {
    const CommandResult r = Cli(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("capture.enabled"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("classify a file instead"), std::string::npos) << r.err;
  }
}

TEST_F(CliTest, SceneRenderFormatFollowsTheExtensionAndOthersAreUsageErrors) {
  const std::string frame = std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd";
  const CommandResult svg =
      Cli({"classify", "--scene", frame, "--render", dir_->File("scene.svg")});
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_EQ(ReadFile(dir_->File("scene.svg")).rfind("<?xml", 0), 0u);
  EXPECT_NE(ReadFile(dir_->File("scene.svg")).find("<svg"), std::string::npos);
  const CommandResult jpg =
      Cli({"classify", "--scene", frame, "--render", dir_->File("scene.jpg")});
  EXPECT_EQ(jpg.exit_code, 2);
  EXPECT_NE(jpg.err.find(".png, .svg or .pdf"), std::string::npos) << jpg.err;
  EXPECT_FALSE(fs::exists(dir_->File("scene.jpg")));
}

// ---------------------------------------------------------------------------------------------
// docs/CLI.md: every ```json NAME block has the shape of the real answer

TEST_F(CliTest, EveryCommandAnswersWithTheShapeDocumentedInCliMd) {
  const auto examples = DocumentedExamples(kRoot + "/docs/CLI.md");
  WriteFile(dir_->File("one.csv"), "file,label\n" + Sample("learn9_obj1.pcd") + ",schema_box\n" +
                                       Sample("learn8_obj2.pcd") + ",box\n" +
                                       dir_->File("missing.pcd") + ",box\n");
  const std::vector<std::pair<std::string, std::vector<std::string>>> calls = {
      {"teach", {"teach", Sample("learn9_obj1.pcd"), "--label", "schema_teach", "--force-store"}},
      {"classify", {"classify", Sample("learn9_obj1.pcd"), "--view", Sample("learn9_obj1.pcd")}},
      {"classify-error", {"classify", dir_->File("missing.pcd")}},
      {"classify-scene",
       {"classify", "--scene", std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd", "--render",
        dir_->File("scene.png")}},
      {"forget", {"forget", "--label", "schema_teach"}},
      {"import", {"import", dir_->File("one.csv")}},
      {"list", {"list"}},
      {"show", {"show", "1"}},
      {"status", {"status"}},
      {"health", {"health"}},
      {"export", {"export", dir_->File("exported")}},
      {"export-instance", {"export", "1", dir_->File("one.pcd"), "--as-taught"}},
      {"backup", {"backup"}},
      {"review", {"review"}},
      {"error", {"show", "987654"}},
  };
  // A raw frame classified as one object: answered unknown, so `review` lists an item.
  ASSERT_EQ(Cli({"classify", std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd"}).exit_code, 0);
  for (const auto& [name, args] : calls) {
    ASSERT_TRUE(examples.count(name)) << "docs/CLI.md has no ```json " << name << " block";
    std::vector<std::string> with_json = {"--json"};
    with_json.insert(with_json.end(), args.begin(), args.end());
    const CommandResult r = Cli(with_json);
    const json actual = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(actual.is_discarded()) << name << ": " << r.out << r.err;
    EXPECT_EQ(ShapeDiff(Shape(examples.at(name)), Shape(actual), name), "") << r.out;
  }
  Cli({"forget", "--label", "schema_box"});
}

// ---------------------------------------------------------------------------------------------
// --check-config runs the start-up checks

class CheckConfigTest : public ::testing::Test {
 protected:
  // `yaml` written to <dir>/etc/affordanced.yaml, checked with --check-config and then started
  // with the same flags (listen, store): the check's exit code and whether the daemon served.
  std::pair<int, bool> CheckThenStart(const std::string& yaml, std::string* check_err) {
    fs::create_directories(dir_.File("etc"));
    Daemon daemon(dir_.File("etc"), yaml);
    const CommandResult check = RunProgram(
        "affordanced", {"--config", dir_.File("etc/affordanced.yaml"), "--listen", daemon.address(),
                        "--store", daemon.store_path(), "--check-config"});
    *check_err = check.err;
    daemon.Start();
    const bool serving = daemon.WaitServing(std::chrono::seconds(60));
    start_log_ = daemon.log();
    if (serving) {
      EXPECT_EQ(daemon.Stop(), 0);
    }
    return {check.exit_code, serving};
  }
  TempDir dir_;
  std::string start_log_;
};

TEST_F(CheckConfigTest, ACopiedConfigWithADanglingSeedManifestFailsTheCheckAndTheStart) {
  // The shipped file, copied elsewhere: its relative seed manifest no longer resolves.
  std::string err;
  const auto [check, start] = CheckThenStart(ReadFile(kRoot + "/config/affordanced.yaml"), &err);
  EXPECT_EQ(check, 1);
  EXPECT_NE(err.find("seed_manifest"), std::string::npos) << err;
  EXPECT_NE(err.find(dir_.File("tests/data/osd_sample/manifest.csv")), std::string::npos) << err;
  EXPECT_FALSE(start);
  EXPECT_NE(start_log_.find("seed_manifest"), std::string::npos) << start_log_;
}

TEST_F(CheckConfigTest, AnOutOfRangeStoreConnectionSettingFailsTheCheckAndTheStart) {
  std::string err;
  const auto [check, start] = CheckThenStart(
      "metrics:\n  listen: ''\npostgresql:\n  statement_timeout_ms: 30000\n  max_connections: 0\n",
      &err);
  EXPECT_EQ(check, 1);
  EXPECT_NE(err.find("postgresql.max_connections: must be within [1, 100]"), std::string::npos)
      << err;
  EXPECT_FALSE(start);
}

TEST_F(CheckConfigTest, AFileTheCheckAcceptsStarts) {
  std::string err;
  const auto [check, start] = CheckThenStart(
      "seed_manifest: " + Sample("manifest.csv") + "\nmetrics:\n  listen: ''\n", &err);
  EXPECT_EQ(check, 0) << err;
  EXPECT_TRUE(start) << start_log_;
}

TEST_F(CheckConfigTest, ABrokenSeedCloudOrMissingStoreDirectoryFailsTheCheck) {
  WriteFile(dir_.File("bad.pcd"), "VERSION 0.7\nFIELDS x y z\nnonsense\n");
  WriteFile(dir_.File("seed.csv"), "file,label\nbad.pcd,box\n");
  WriteFile(dir_.File("bad_seed.yaml"), "seed_manifest: seed.csv\n");
  CommandResult r =
      RunProgram("affordanced", {"--config", dir_.File("bad_seed.yaml"), "--check-config"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.pcd"), std::string::npos) << r.err;

  WriteFile(dir_.File("no_store_dir.yaml"), "store: absent/dir/kb.db\n");
  r = RunProgram("affordanced", {"--config", dir_.File("no_store_dir.yaml"), "--check-config"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("store:"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace affordance::testing
