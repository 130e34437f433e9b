#pragma once
// The one daemon test harness: runs the real affordanced binary (BIN_DIR) as a child process on a
// free loopback port with its own temporary directory, store and config, its own environment
// (NOTIFY_SOCKET, WATCHDOG_USEC, ...), signals, pid and RSS, and channels that may carry TLS and
// a token (client/credentials.h); and the real `affordance` CLI.
#include <grpcpp/grpcpp.h>
#include <sys/types.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "affordance/v1/affordance.grpc.pb.h"
#include "client/credentials.h"

namespace affordance::testing {

// A fresh directory under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

int FreeLoopbackPort();
std::string ReadFile(const std::string& path);
void WriteFile(const std::string& path, const std::string& bytes);
std::string SampleDir();  // tests/data/osd_sample
// A Classify answer (ranked labels and neighbours with their scores) as a comparable string.
std::string Answer(const v1::ClassifyResponse& response);

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs BIN_DIR/affordance with `args` (no shell); bounded by `timeout`.
CommandResult RunCli(const std::vector<std::string>& args,
                     std::chrono::seconds timeout = std::chrono::seconds(120));
// What a spawned program gets besides its arguments: standard input from a file (empty: the
// test's own) and environment changes (a null value unsets the variable).
struct ProcessInput {
  std::string stdin_path;
  std::map<std::string, std::optional<std::string>> env;
};
// Runs BIN_DIR/<program> ("affordance", "affordanced") with `args` and `input` (no shell).
CommandResult RunProgram(const std::string& program, const std::vector<std::string>& args,
                         const ProcessInput& input = {},
                         std::chrono::seconds timeout = std::chrono::seconds(120));

class Daemon {
 public:
  // `config_yaml` is written to <dir>/affordanced.yaml; listen and store are passed as flags.
  Daemon(const std::string& dir, const std::string& config_yaml);
  ~Daemon();  // SIGKILLs a daemon still running

  // Starts the process (with set_environment's variables; the systemd ones only when set there);
  // does not wait.
  void Start(const std::vector<std::string>& extra_args = {});
  void set_environment(std::vector<std::pair<std::string, std::string>> env) {
    env_ = std::move(env);
  }
  // Runs the daemon through a wrapper that execs it (same pid), e.g. {"fiu-run", "-x"}.
  void set_command_prefix(std::vector<std::string> prefix) { prefix_ = std::move(prefix); }
  // Waits until the standard health check answers SERVING; false on timeout or exit.
  bool WaitServing(std::chrono::seconds timeout = std::chrono::seconds(60));
  // SIGTERM, then waits for the exit; returns the exit code (-1: had to be killed / by signal).
  int Stop(std::chrono::seconds timeout = std::chrono::seconds(30));
  // Waits for the process to end by itself: exit code, -1 when killed by a signal, -2 on timeout
  // (still running).
  int WaitExit(std::chrono::milliseconds timeout);
  void Signal(int signal) const;
  pid_t pid() const { return pid_; }
  long RssKb() const;  // VmRSS of the running daemon, -1 when unknown
  bool running() const { return pid_ > 0; }
  // SIGKILL and reap (a crash: nothing of the daemon's shutdown runs).
  void Kill();

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  int port() const { return port_; }
  void set_port(int port) { port_ = port; }
  const std::string& store_path() const { return store_path_; }
  // Before Start: another store (a shared PostgreSQL URI, another daemon's file).
  void set_store_path(std::string locator) { store_path_ = std::move(locator); }
  std::string log() const;  // the daemon's stderr so far

  // Channels with the set_channel_options credentials (default: plaintext, no token).
  void set_channel_options(client::CredentialOptions options) { channel_options_ = options; }
  std::shared_ptr<grpc::Channel> Channel(const client::CredentialOptions& options) const;
  std::shared_ptr<grpc::Channel> Channel() const { return Channel(channel_options_); }
  std::unique_ptr<v1::Affordance::Stub> Stub() const;
  // "SERVING", "NOT_SERVING", or the gRPC error code name.
  std::string Health() const;
  // CLI against this daemon: `affordance --server ADDR args...`.
  CommandResult Cli(const std::vector<std::string>& args) const;

 private:
  std::string dir_;
  std::string config_path_;
  std::string store_path_;
  std::string log_path_;
  int port_ = 0;
  pid_t pid_ = -1;
  std::vector<std::pair<std::string, std::string>> env_;
  std::vector<std::string> prefix_;
  client::CredentialOptions channel_options_;
};

}  // namespace affordance::testing
