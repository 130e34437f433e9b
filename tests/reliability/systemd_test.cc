// systemd integration without systemd: the real daemon notifies an AF_UNIX datagram socket
// (READY=1 once serving, WATCHDOG=1 while healthy, STOPPING=1 on SIGTERM); the shipped unit
// passes `systemd-analyze verify` and its exposure score stays low.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>

#include "reliability_helpers.h"

namespace affordance::testing {
namespace {

const char* kConfig = "log_level: info\nseed_manifest: ''\nmetrics: {listen: ''}\n";

// A bound datagram socket collecting sd_notify messages.
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path) : path_(path) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", path.c_str());
    bound_ = bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
    timeval timeout{0, 100'000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  }
  ~NotifySocket() { close(fd_); }
  bool bound() const { return bound_; }

  // Messages received until one contains `needle` or the timeout; all of them, in order.
  std::vector<std::string> ReadUntil(const std::string& needle, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      char buffer[4096];
      const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
      if (n <= 0) continue;
      messages_.emplace_back(buffer, static_cast<std::size_t>(n));
      if (messages_.back().find(needle) != std::string::npos) break;
    }
    return messages_;
  }
  int Count(const std::string& needle) const {
    int n = 0;
    for (const auto& m : messages_) n += m.find(needle) != std::string::npos;
    return n;
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
  std::vector<std::string> messages_;
};

bool Contains(const std::vector<std::string>& messages, const std::string& needle) {
  for (const auto& m : messages) {
    if (m.find(needle) != std::string::npos) return true;
  }
  return false;
}

TEST(Systemd, NotifiesReadyWatchdogAndStopping) {
  TempDir dir;
  NotifySocket notify(dir.File("notify.sock"));
  ASSERT_TRUE(notify.bound());
  Daemon daemon(dir.path(), kConfig);
  // WATCHDOG_PID is omitted: sd_watchdog_enabled then accepts any pid.
  daemon.set_environment({{"NOTIFY_SOCKET", dir.File("notify.sock")}, {"WATCHDOG_USEC", "400000"}});
  daemon.Start();
  auto messages = notify.ReadUntil("READY=1", std::chrono::seconds(60));
  ASSERT_TRUE(Contains(messages, "READY=1")) << daemon.log();
  // Ready means serving: health answers SERVING at once.
  EXPECT_EQ(daemon.Health(), "SERVING");
  messages = notify.ReadUntil("never", std::chrono::seconds(2));
  EXPECT_GE(notify.Count("WATCHDOG=1"), 3) << "pings every 100 ms while healthy";
  daemon.Signal(SIGTERM);
  messages = notify.ReadUntil("STOPPING=1", std::chrono::seconds(30));
  EXPECT_TRUE(Contains(messages, "STOPPING=1"));
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0) << daemon.log();
  // READY came before STOPPING.
  std::size_t ready = 0, stopping = 0;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    if (messages[i].find("READY=1") != std::string::npos && !ready) ready = i + 1;
    if (messages[i].find("STOPPING=1") != std::string::npos) stopping = i + 1;
  }
  EXPECT_GT(ready, 0u);
  EXPECT_GT(stopping, ready);
}

TEST(Systemd, NoWatchdogPingsUnlessAsked) {
  TempDir dir;
  NotifySocket notify(dir.File("notify.sock"));
  Daemon daemon(dir.path(), kConfig);
  daemon.set_environment({{"NOTIFY_SOCKET", dir.File("notify.sock")}});
  daemon.Start();
  ASSERT_TRUE(Contains(notify.ReadUntil("READY=1", std::chrono::seconds(60)), "READY=1"));
  notify.ReadUntil("never", std::chrono::seconds(1));
  EXPECT_EQ(notify.Count("WATCHDOG=1"), 0);
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
}

TEST(Systemd, JournalStreamOfAnotherFileKeepsStderrLogging) {
  // $JOURNAL_STREAM naming a different file than stderr (e.g. inherited) must not swallow logs.
  TempDir dir;
  Daemon daemon(dir.path(), kConfig);
  daemon.set_environment({{"JOURNAL_STREAM", "1:1"}});
  daemon.Start();
  ASSERT_TRUE(daemon.WaitServing()) << daemon.log();
  daemon.Signal(SIGTERM);
  EXPECT_EQ(daemon.WaitExit(std::chrono::seconds(30)), 0);
  EXPECT_NE(daemon.log().find("SERVING"), std::string::npos);
}

// Runs a shell command; exit status and combined output.
std::pair<int, std::string> Shell(const std::string& command) {
  std::string output;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return {-1, ""};
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

bool HaveSystemdAnalyze() { return Shell("command -v systemd-analyze").first == 0; }

// The shipped unit with ExecStart pointing at the built binary.
std::string UnitCopy(const TempDir& dir) {
  std::string unit = ReadFile(std::string(TEST_DATA_DIR) + "/../../deploy/affordanced.service");
  unit = std::regex_replace(unit, std::regex("ExecStart=/usr/bin/affordanced"),
                            "ExecStart=" + std::string(BIN_DIR) + "/affordanced");
  const std::string path = dir.File("affordanced.service");
  WriteFile(path, unit);
  return path;
}

TEST(Systemd, UnitVerifies) {
  if (!HaveSystemdAnalyze()) GTEST_SKIP() << "systemd-analyze not installed";
  TempDir dir;
  const std::string unit = UnitCopy(dir);
  const auto [code, output] = Shell("systemd-analyze verify " + unit);
  // Lines about the unit itself are failures; notes about other units on the host are not.
  std::vector<std::string> own;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("affordanced.service") != std::string::npos) own.push_back(line);
  }
  EXPECT_TRUE(own.empty()) << output;
  EXPECT_EQ(code, 0) << output;
}

TEST(Systemd, SecurityExposureIsAtMostTwo) {
  if (!HaveSystemdAnalyze()) GTEST_SKIP() << "systemd-analyze not installed";
  TempDir dir;
  const std::string unit = UnitCopy(dir);
  const auto [code, output] = Shell("systemd-analyze security --offline=yes --no-pager " + unit);
  std::smatch match;
  ASSERT_TRUE(std::regex_search(output, match,
                                std::regex("Overall exposure level for [^:]+: "
                                           "([0-9]+\\.[0-9]+)")))
      << output;
  const double exposure = std::stod(match[1]);
  std::printf("systemd-analyze security exposure: %.1f\n", exposure);
  EXPECT_LE(exposure, 2.0) << output;
}

}  // namespace
}  // namespace affordance::testing
