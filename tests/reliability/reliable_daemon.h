#pragma once
// Test helper for the reliability suites: the real affordanced (BIN_DIR) as a child process with
// its own environment (NOTIFY_SOCKET, WATCHDOG_USEC, ...), signals, pid and RSS, and channels
// that may carry TLS and a token (client/credentials.h).
#include <sys/types.h>

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../server/daemon_process.h"
#include "affordance/v1/affordance.grpc.pb.h"
#include "client/credentials.h"

namespace affordance::testing {

// True in an AddressSanitizer build (-DAFFORDANCE_SANITIZE=ON, GCC or clang): suites whose
// measurement or tooling ASan changes (RSS, LD_PRELOAD wrappers) adapt (docs/RELIABILITY.md).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

class ReliableDaemon {
 public:
  // Writes `config_yaml` to <dir>/affordanced.yaml; --listen and --store are passed as flags.
  ReliableDaemon(const std::string& dir, const std::string& config_yaml);
  ~ReliableDaemon();  // SIGKILLs a daemon still running

  void Start(const std::vector<std::pair<std::string, std::string>>& env = {});
  // Health SERVING over the configured channel options; false on timeout or exit.
  bool WaitServing(std::chrono::seconds timeout = std::chrono::seconds(60));
  void Signal(int signal) const;
  // Waits for the exit; exit code, -1 when killed by a signal, -2 on timeout (still running).
  int WaitExit(std::chrono::milliseconds timeout);
  // SIGKILL and reap.
  void Kill();
  pid_t pid() const { return pid_; }
  long RssKb() const;  // VmRSS of the running daemon, -1 when unknown

  void set_channel_options(client::CredentialOptions options) { channel_options_ = options; }
  // Runs the daemon through a wrapper that execs it (same pid), e.g. {"fiu-run", "-x"}.
  void set_command_prefix(std::vector<std::string> prefix) { prefix_ = std::move(prefix); }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  const std::string& store_path() const { return store_path_; }
  void set_store_path(std::string path) { store_path_ = std::move(path); }
  std::string log() const;
  std::shared_ptr<grpc::Channel> Channel(const client::CredentialOptions& options) const;
  std::shared_ptr<grpc::Channel> Channel() const { return Channel(channel_options_); }
  std::unique_ptr<v1::Affordance::Stub> Stub() const { return v1::Affordance::NewStub(Channel()); }
  std::string Health() const;  // "SERVING", "NOT_SERVING" or "ERROR_<code>"

 private:
  std::string dir_, config_path_, store_path_, log_path_;
  int port_;
  pid_t pid_ = -1;
  client::CredentialOptions channel_options_;
  std::vector<std::string> prefix_;
};

std::unique_ptr<grpc::ClientContext> Deadline(int seconds = 60);

// Hostile-client helpers (hostile_test, soak):
// health over a connection of its own (gRPC would otherwise reuse a pooled one, and a listener
// that stopped accepting would go unnoticed): "SERVING", "NOT_SERVING" or "ERROR_<code>".
std::string FreshHealth(const std::string& address, int deadline_s = 3);
// A plain TCP connection to 127.0.0.1:port that sends nothing; -1 when it fails.
int ConnectRaw(int port);
// The port of "HOST:PORT".
int PortOf(const std::string& address);
// The peak resident set (VmHWM) of a process, in KiB; -1 when unknown.
long PeakRssKb(pid_t pid);
// A 174-byte binary_compressed PCD declaring 5 M points whose payload is one byte.
std::string CompressedBombPcd();
// The sample clouds of tests/data/osd_sample (file bytes), for Teach and Classify.
std::vector<std::string> SampleClouds();
grpc::Status TeachBytes(v1::Affordance::Stub& stub, const std::string& bytes,
                        const std::string& label, v1::TeachResponse* response);
// Every instance id, through ListInstances pages.
std::vector<std::int64_t> ListIds(v1::Affordance::Stub& stub, grpc::Status* status);

}  // namespace affordance::testing
