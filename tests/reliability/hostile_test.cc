// Hostile but realistic clients against the real daemon on loopback, with the shipped defaults
// unless a test says otherwise: one test per finding of the hostile-load review (descriptor
// exhaustion, health under load, compressed bombs, two daemons on one store, the camera right,
// log and terminal injection, backups, and the low findings).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

using Code = grpc::StatusCode;
using Clock = std::chrono::steady_clock;

const std::string kQuiet = "metrics: {listen: ''}\n";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

int CountContaining(const std::string& text, const std::string& needle) {
  int n = 0;
  for (const std::string& line : Lines(text)) n += line.find(needle) != std::string::npos;
  return n;
}

class HostileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    clouds_ = SampleClouds();
    ASSERT_GE(clouds_.size(), 2u);
  }
  std::string Seeded(const std::string& extra = "") const {
    return "seed_manifest: " + SampleDir() + "/manifest.csv\n" + kQuiet + extra;
  }
  client::CredentialOptions As(const std::string& token_file) const {
    client::CredentialOptions o;
    if (!token_file.empty()) o.token_file = dir_.File(token_file);
    return o;
  }
  TempDir dir_;
  std::vector<std::string> clouds_;
};

// Critical: 1 100 idle connections against a descriptor limit of 1 024 once deafened gRPC's
// listener for good (accept4 EMFILE), while health in-process still passed.
TEST_F(HostileTest, DescriptorExhaustionDoesNotDeafenTheListener) {
  rlimit own{};
  getrlimit(RLIMIT_NOFILE, &own);
  if (own.rlim_max < 1400) GTEST_SKIP() << "the test needs 1400 descriptors of its own";
  own.rlim_cur = own.rlim_max;
  setrlimit(RLIMIT_NOFILE, &own);

  Daemon daemon(dir_.path(), Seeded("log_level: warn\n"));
  daemon.set_command_prefix({"prlimit", "--nofile=1024:1024"});
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const int port = PortOf(daemon.address());

  std::vector<int> flood;
  for (int i = 0; i < 1100; ++i) {
    const int fd = ConnectRaw(port);
    if (fd >= 0) flood.push_back(fd);
  }
  EXPECT_GE(flood.size(), 1000u);
  // While the flood holds its connections, a new client still gets an answer: the silent ones
  // are evicted to make room.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  int answered_during = 0;
  for (int i = 0; i < 5; ++i) answered_during += FreshHealth(daemon.address()) == "SERVING";
  EXPECT_EQ(answered_during, 5) << daemon.log();
  for (int fd : flood) close(fd);

  // And after it: the listener still accepts, and serves a real call.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(FreshHealth(daemon.address()), "SERVING") << daemon.log();
  v1::ClassifyRequest request;
  request.mutable_cloud()->set_file(clouds_[0]);
  v1::ClassifyResponse response;
  EXPECT_TRUE(daemon.Stub()->Classify(Deadline().get(), request, &response).ok());
  EXPECT_EQ(daemon.log().find("Too many open files"), std::string::npos) << daemon.log();
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0) << daemon.log();
}

// High: 12 classifying clients took every gRPC thread; calls and health checks got gRPC's own
// "Server Threadpool Exhausted" and the daemon's admission limit never engaged.
TEST_F(HostileTest, HealthAnswersWhileTwelveClientsClassify) {
  Daemon daemon(dir_.path(), Seeded("log_level: error\n"));
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::map<std::string, int> outcomes;  // code + message class
  int pushbacks = 0;
  std::vector<std::thread> clients;
  for (int c = 0; c < 12; ++c) {
    clients.emplace_back([&, c] {
      auto stub = daemon.Stub();
      for (int n = 0; !stop; ++n) {
        v1::ClassifyRequest request;
        request.mutable_cloud()->set_file(clouds_[(n + c) % clouds_.size()]);
        v1::ClassifyResponse response;
        grpc::ClientContext context;
        context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
        const grpc::Status status = stub->Classify(&context, request, &response);
        std::lock_guard lock(mutex);
        std::string key = std::to_string(status.error_code());
        if (status.error_code() == Code::RESOURCE_EXHAUSTED) {
          key += status.error_message().rfind("too many requests in flight", 0) == 0
                     ? " daemon"
                     : " other: " + status.error_message();
          pushbacks += context.GetServerTrailingMetadata().count("grpc-retry-pushback-ms") > 0;
        }
        ++outcomes[key];
      }
    });
  }
  int serving = 0;
  for (int i = 0; i < 20; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    serving += FreshHealth(daemon.address()) == "SERVING";
  }
  stop = true;
  for (auto& t : clients) t.join();
  EXPECT_EQ(serving, 20);
  int ok = 0, refused_by_daemon = 0, other = 0;
  for (const auto& [key, count] : outcomes) {
    if (key == "0") {
      ok += count;
    } else if (key == std::to_string(Code::RESOURCE_EXHAUSTED) + " daemon") {
      refused_by_daemon += count;
    } else {
      other += count;
      ADD_FAILURE() << count << " x " << key;
    }
  }
  EXPECT_GT(ok, 0);
  EXPECT_EQ(other, 0);
  EXPECT_EQ(pushbacks, refused_by_daemon);  // every refusal carries the retry hint
  std::cout << "[ hostile ] 12 clients: " << ok << " answered, " << refused_by_daemon
            << " refused by admission, health " << serving << "/20\n";
}

// High: a 174-byte binary_compressed PCD declaring 5 M points made the daemon allocate and
// zero-fill ~260 MB before it found the payload was 1 byte.
TEST_F(HostileTest, CompressedBombsAreRefusedBeforeAllocation) {
  Daemon daemon(dir_.path(), Seeded("log_level: error\n"));
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  const std::string bomb = CompressedBombPcd();
  ASSERT_LT(bomb.size(), 200u);
  const long peak_before = PeakRssKb(daemon.pid());
  std::atomic<int> invalid{0}, other{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 16; ++c) {
    clients.emplace_back([&] {
      auto stub = daemon.Stub();
      for (int n = 0; n < 10; ++n) {
        v1::ClassifyRequest request;
        request.mutable_cloud()->set_file(bomb);
        v1::ClassifyResponse response;
        const grpc::Status s = stub->Classify(Deadline().get(), request, &response);
        if (s.error_code() == Code::INVALID_ARGUMENT &&
            s.error_message().find("LZF") != std::string::npos) {
          ++invalid;
        } else if (s.error_code() != Code::RESOURCE_EXHAUSTED) {  // admission may refuse some
          ++other;
        }
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_GT(invalid.load(), 0);
  EXPECT_EQ(other.load(), 0);
  const long growth_mb = (PeakRssKb(daemon.pid()) - peak_before) / 1024;
  std::cout << "[ hostile ] 160 bombs: peak RSS grew by " << growth_mb << " MB\n";
  if (!kAddressSanitizer) {
    EXPECT_LT(growth_mb, 64);  // one bomb alone used to take ~60 MB
  }
  EXPECT_EQ(FreshHealth(daemon.address()), "SERVING");
}

// High: two daemons started on one store file and served diverging views.
TEST_F(HostileTest, SecondDaemonOnOneStoreExitsNamingTheHolder) {
  Daemon first(dir_.path(), Seeded());
  first.Start();
  ASSERT_TRUE(first.WaitServing()) << first.log();
  TempDir other_dir;
  Daemon second(other_dir.path(), kQuiet);
  second.set_store_path(first.store_path());
  second.Start();
  EXPECT_EQ(second.WaitExit(std::chrono::seconds(30)), 1) << second.log();
  EXPECT_NE(second.log().find("in use by another process (pid " + std::to_string(first.pid())),
            std::string::npos)
      << second.log();
  EXPECT_EQ(FreshHealth(first.address()), "SERVING");
  // The lock goes with its holder, however it ends.
  first.Kill();
  Daemon third(other_dir.path(), kQuiet);
  third.set_store_path(first.store_path());
  third.Start();
  EXPECT_TRUE(third.WaitServing()) << third.log();
}

// Medium: a read token reached the camera through ClassifyScene from the Kinect.
TEST_F(HostileTest, TheCameraNeedsTheCaptureRight) {
  WriteFile(dir_.File("read_token"), "r-0123456789\n");
  WriteFile(dir_.File("write_token"), "w-0123456789\n");
  const std::string tokens =
      "security: {read_token_file: read_token, write_token_file: write_token";
  const std::string camera_off = "capture: {enabled: false}\n";
  auto kinect_calls = [&](Daemon& daemon, const std::string& token) {
    auto stub = v1::Affordance::NewStub(daemon.Channel(As(token)));
    std::vector<Code> codes;
    v1::ClassifyRequest classify;
    classify.set_source(v1::CLOUD_SOURCE_KINECT);
    v1::ClassifyResponse classified;
    codes.push_back(stub->Classify(Deadline().get(), classify, &classified).error_code());
    v1::ClassifySceneRequest scene;
    scene.set_source(v1::CLOUD_SOURCE_KINECT);
    scene.set_include_cloud(true);
    v1::ClassifySceneResponse scened;
    codes.push_back(stub->ClassifyScene(Deadline().get(), scene, &scened).error_code());
    v1::CaptureRequest capture;
    v1::CaptureResponse captured;
    codes.push_back(stub->Capture(Deadline().get(), capture, &captured).error_code());
    return codes;
  };
  const std::vector<Code> denied(3, Code::PERMISSION_DENIED);
  const std::vector<Code> reached(3, Code::FAILED_PRECONDITION);  // capture disabled: past auth
  {
    Daemon daemon(dir_.path(), Seeded(tokens + "}\n" + camera_off));
    daemon.Start();
    ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
    EXPECT_EQ(kinect_calls(daemon, "read_token"), denied);
    EXPECT_EQ(kinect_calls(daemon, "write_token"), reached);
    v1::ClassifyRequest upload;  // the read token still classifies uploads
    upload.mutable_cloud()->set_file(clouds_[0]);
    v1::ClassifyResponse response;
    auto reader = v1::Affordance::NewStub(daemon.Channel(As("read_token")));
    EXPECT_TRUE(reader->Classify(Deadline().get(), upload, &response).ok());
  }
  {  // the role table grants the camera to the read token
    TempDir other;
    for (const char* f : {"read_token", "write_token"}) {
      std::filesystem::copy_file(dir_.File(f), other.File(f));
    }
    Daemon daemon(other.path(),
                  Seeded(tokens + ", read_token_rights: [read, capture]}\n" + camera_off));
    daemon.Start();
    ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
    auto stub = v1::Affordance::NewStub(daemon.Channel([&] {
      client::CredentialOptions o;
      o.token_file = other.File("read_token");
      return o;
    }()));
    v1::CaptureRequest capture;
    v1::CaptureResponse captured;
    EXPECT_EQ(stub->Capture(Deadline().get(), capture, &captured).error_code(),
              Code::FAILED_PRECONDITION);
  }
}

// Medium: refused labels, Forget labels, names, notes and Backup paths reached the log raw (a
// forged "[critical]" line, a 1 MB line), and list/show printed escape sequences.
TEST_F(HostileTest, ClientTextCannotForgeLogLinesOrReachTheTerminal) {
  Daemon daemon(dir_.path(), Seeded());
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  auto teach = [&](const std::string& label, const std::string& name, const std::string& note) {
    v1::TeachRequest request;
    request.mutable_cloud()->set_file(clouds_[0]);
    request.add_labels(label);
    request.set_name(name);
    request.set_note(note);
    v1::TeachResponse response;
    return stub->Teach(Deadline().get(), request, &response);
  };
  const grpc::Status forged = teach("box\n[critical] forged", "", "");
  EXPECT_EQ(forged.error_code(), Code::INVALID_ARGUMENT);
  EXPECT_EQ(forged.error_message().find('\n'), std::string::npos);
  EXPECT_EQ(teach("box", std::string(10u << 20, 'n'), "").error_code(), Code::INVALID_ARGUMENT);
  EXPECT_EQ(teach("box", "evil\x1b[2J", "").error_code(), Code::INVALID_ARGUMENT);
  EXPECT_EQ(teach("box", "", std::string(5000, 'x')).error_code(), Code::INVALID_ARGUMENT);
  EXPECT_TRUE(teach("box", "Küche left", "a note").ok());  // UTF-8 text is fine
  v1::ForgetRequest forget;
  forget.set_label(std::string(1u << 20, 'L'));
  v1::ForgetResponse forgotten;
  EXPECT_EQ(stub->Forget(Deadline().get(), forget, &forgotten).error_code(),
            Code::INVALID_ARGUMENT);
  v1::BackupRequest backup;
  backup.set_destination_path("/tmp/x\n[critical] forged backup");
  v1::BackupResponse backed_up;
  EXPECT_EQ(stub->Backup(Deadline().get(), backup, &backed_up).error_code(),
            Code::INVALID_ARGUMENT);

  const std::string log = daemon.log();
  for (const std::string& line : Lines(log)) {
    EXPECT_EQ(line.rfind("[critical] forged", 0), std::string::npos) << line;
    EXPECT_LT(line.size(), 2000u) << line.substr(0, 200);
  }
  EXPECT_NE(log.find("box\\x0a[critical] forged"), std::string::npos) << log;

  // A name with an escape sequence already in a store (written before validation existed) is
  // printed escaped by the CLI.
  daemon.Signal(SIGTERM);
  ASSERT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(daemon.store_path().c_str(), &db), SQLITE_OK);
  // (A store from before the metadata checksum: the daemon stamps the row when it opens it.)
  ASSERT_EQ(sqlite3_exec(db,
                         "UPDATE instances SET name = 'evil' || char(27) || '[2J', "
                         "metadata_crc32 = NULL WHERE id = 1",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"list"}, std::vector<std::string>{"show", "1"}}) {
    std::vector<std::string> args = command;
    args.insert(args.begin(), {"--server", daemon.address()});
    const CommandResult shown = RunCli(args);
    EXPECT_EQ(shown.exit_code, 0) << shown.err;
    EXPECT_EQ(shown.out.find('\x1b'), std::string::npos) << command[0];
    EXPECT_NE(shown.out.find("evil\\x1b[2J"), std::string::npos) << shown.out;
  }
}

// Medium: Backup wrote to any absolute path the daemon could write, and its errors told whether
// a file existed (and leaked the daemon's pid in a temporary name).
TEST_F(HostileTest, BackupsGoOnlyIntoTheBackupDirectory) {
  Daemon daemon(dir_.path(), Seeded());
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  const std::string outside = dir_.File("outside.db");
  WriteFile(dir_.File("exists.db"), "x");
  for (const std::string& destination : {outside, dir_.File("exists.db"), std::string("x.db")}) {
    v1::BackupRequest request;
    request.set_destination_path(destination);
    v1::BackupResponse response;
    const grpc::Status s = stub->Backup(Deadline().get(), request, &response);
    EXPECT_EQ(s.error_code(), Code::INVALID_ARGUMENT) << destination;
    EXPECT_EQ(s.error_message().find("exist"), std::string::npos) << s.error_message();
  }
  EXPECT_FALSE(std::filesystem::exists(outside));
  std::set<std::string> paths;
  for (int i = 0; i < 2; ++i) {
    v1::BackupResponse response;
    ASSERT_TRUE(stub->Backup(Deadline().get(), {}, &response).ok());
    EXPECT_EQ(std::filesystem::path(response.path()).parent_path(),
              std::filesystem::path(dir_.File("backups")));
    EXPECT_GT(std::filesystem::file_size(response.path()), 0u);
    paths.insert(response.path());
  }
  EXPECT_EQ(paths.size(), 2u);
  for (const auto& entry : std::filesystem::directory_iterator(dir_.File("backups"))) {
    EXPECT_EQ(entry.path().string().find("partial"), std::string::npos) << entry.path();
  }
}

// Low: serving without authentication on a non-loopback address passed --check-config quietly.
TEST_F(HostileTest, CheckConfigWarnsAboutAnOpenNonLoopbackListener) {
  const std::string out = dir_.File("check.out"), err = dir_.File("check.err");
  auto check = [&](const std::string& listen) {
    const std::string command = std::string(BIN_DIR) + "/affordanced --check-config --listen " +
                                listen + " --store " + dir_.File("k.db") + " >" + out + " 2>" + err;
    return WEXITSTATUS(std::system(command.c_str()));
  };
  EXPECT_EQ(check("0.0.0.0:50051"), 0);
  EXPECT_NE(ReadFile(err).find("warning: listen 0.0.0.0:50051 is reachable from other machines"),
            std::string::npos)
      << ReadFile(err);
  EXPECT_EQ(check("127.0.0.1:50051"), 0);
  EXPECT_EQ(ReadFile(err).find("warning"), std::string::npos) << ReadFile(err);
}

// Low: every failed authentication was logged (7 200 lines for 7 200 tries).
TEST_F(HostileTest, FailedAuthenticationIsLoggedRateLimited) {
  WriteFile(dir_.File("write_token"), "w-0123456789\n");
  Daemon daemon(dir_.path(), Seeded("security: {write_token_file: write_token}\n"));
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  auto stub = daemon.Stub();
  int refused = 0;
  for (int i = 0; i < 300; ++i) {
    v1::ForgetRequest request;
    request.set_id(1);
    v1::ForgetResponse response;
    refused +=
        stub->Forget(Deadline().get(), request, &response).error_code() == Code::UNAUTHENTICATED;
  }
  EXPECT_EQ(refused, 300);
  const int lines = CountContaining(daemon.log(), "status=UNAUTHENTICATED");
  EXPECT_GT(lines, 0);
  EXPECT_LE(lines, 40) << "auth failures logged one line each";
}

// Low: one slow client on the metrics port blinded it (a byte every 1.9 s kept the single
// serving thread for hours).
TEST_F(HostileTest, SlowMetricsClientDoesNotBlindTheEndpoint) {
  const int metrics_port = FreeLoopbackPort();
  Daemon daemon(dir_.path(), "seed_manifest: " + SampleDir() +
                                 "/manifest.csv\nmetrics: {listen: '127.0.0.1:" +
                                 std::to_string(metrics_port) + "'}\n");
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  std::atomic<bool> stop{false};
  std::thread slowloris([&] {
    while (!stop) {
      const int fd = ConnectRaw(metrics_port);
      for (int i = 0; i < 40 && !stop && fd >= 0; ++i) {
        if (send(fd, "G", 1, MSG_NOSIGNAL) != 1) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
      }
      if (fd >= 0) close(fd);
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto start = Clock::now();
  std::string body;
  const int fd = ConnectRaw(metrics_port);
  ASSERT_GE(fd, 0);
  const std::string get = "GET /metrics HTTP/1.0\r\n\r\n";
  ASSERT_EQ(send(fd, get.data(), get.size(), MSG_NOSIGNAL), static_cast<ssize_t>(get.size()));
  char buffer[4096];
  pollfd p{fd, POLLIN, 0};
  while (poll(&p, 1, 10000) > 0) {
    const ssize_t n = recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) break;
    body.append(buffer, static_cast<std::size_t>(n));
  }
  close(fd);
  const double waited_s = std::chrono::duration<double>(Clock::now() - start).count();
  stop = true;
  slowloris.join();
  EXPECT_NE(body.find("affordanced_serving 1"), std::string::npos) << body.substr(0, 300);
  EXPECT_LT(waited_s, 8.0);  // one slow connection holds the endpoint 2 s at most
}

// Low: an empty (0-byte) store file was silently seeded as a new knowledge base.
TEST_F(HostileTest, EmptyStoreFileIsRefused) {
  Daemon daemon(dir_.path(), Seeded());
  WriteFile(daemon.store_path(), "");
  daemon.Start();
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 1) << daemon.log();
  EXPECT_NE(daemon.log().find("empty file (0 bytes)"), std::string::npos) << daemon.log();
  EXPECT_EQ(std::filesystem::file_size(daemon.store_path()), 0u);  // left for the operator
}

// Low: a seed interrupted part-way (a full disk, a bad file) left a half-seeded store that was
// never completed, since the next start saw a non-empty store.
TEST_F(HostileTest, InterruptedSeedIsCompletedOnTheNextStart) {
  const std::string good = ReadFile(SampleDir() + "/manifest.csv");
  std::string broken;
  int rows = 0;
  for (const std::string& line : Lines(good)) {
    if (line.empty()) continue;
    const bool header = line.rfind("file", 0) == 0;
    broken += (header ? line : SampleDir() + "/" + line) + "\n";
    rows += header ? 0 : 1;
  }
  ASSERT_GE(rows, 3);
  WriteFile(dir_.File("broken.pcd"), "not a cloud");
  broken += dir_.File("broken.pcd") + ",box\n";
  WriteFile(dir_.File("seed.csv"), broken);
  Daemon daemon(dir_.path(), kQuiet + "seed_manifest: seed.csv\n");
  daemon.Start();
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(60)), 1) << daemon.log();
  // The good rows alone complete the seed on the next start.
  std::string fixed;
  for (const std::string& line : Lines(broken)) {
    if (line.find("broken.pcd") == std::string::npos) fixed += line + "\n";
  }
  WriteFile(dir_.File("seed.csv"), fixed);
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  v1::GetStatusResponse status;
  ASSERT_TRUE(daemon.Stub()->GetStatus(Deadline().get(), {}, &status).ok());
  EXPECT_EQ(status.instances(), rows);
}

// Low: labels and metadata carried no checksum (a flipped label loaded silently).
TEST_F(HostileTest, TamperedLabelIsFoundByVerifyAndRefusedAtStart) {
  Daemon daemon(dir_.path(), Seeded());
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  daemon.Signal(SIGTERM);
  ASSERT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
  const std::string verify = std::string(BIN_DIR) + "/affordance-admin verify --store " +
                             daemon.store_path() + " >" + dir_.File("verify.out") + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(verify.c_str())), 0) << ReadFile(dir_.File("verify.out"));
  EXPECT_NE(ReadFile(dir_.File("verify.out")).find(": OK, schema v"), std::string::npos);

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(daemon.store_path().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE instance_labels SET label = 'graspable' WHERE instance_id = 1",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  EXPECT_EQ(WEXITSTATUS(std::system(verify.c_str())), 1);
  const std::string found = ReadFile(dir_.File("verify.out"));
  EXPECT_NE(found.find("instance 1"), std::string::npos) << found;
  EXPECT_NE(found.find("labels or metadata fail their checksum"), std::string::npos) << found;
  daemon.Start();
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 1) << daemon.log();
  EXPECT_NE(daemon.log().find("fail their checksum"), std::string::npos) << daemon.log();
}

}  // namespace
}  // namespace affordance::testing
