#include "daemon_process.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"

namespace affordance::testing {
namespace {

using Clock = std::chrono::steady_clock;

// Waits for `pid` up to `timeout`; exit code, -1 for a signal, -2 still running.
int WaitPid(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (r < 0) return -1;
    if (Clock::now() > end) return -2;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

pid_t Spawn(const std::vector<std::string>& argv, const std::string& out_path,
            const std::string& err_path, const ProcessInput& input = {}) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (out >= 0) dup2(out, STDOUT_FILENO);
    if (err >= 0) dup2(err, STDERR_FILENO);
    if (!input.stdin_path.empty()) {
      const int in = open(input.stdin_path.c_str(), O_RDONLY);
      if (in >= 0) dup2(in, STDIN_FILENO);
    }
    for (const auto& [name, value] : input.env) {
      if (value) {
        setenv(name.c_str(), value->c_str(), 1);
      } else {
        unsetenv(name.c_str());
      }
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());  // a command prefix (fiu-run) is found on PATH
    _exit(127);
  }
  return pid;
}

}  // namespace

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "affordance-test-XXXXXX");
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}
TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

int FreeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

std::string Answer(const v1::ClassifyResponse& response) {
  std::string s;
  for (const auto& l : response.labels()) s += l.label() + "=" + std::to_string(l.score()) + " ";
  for (const auto& n : response.nearest())
    s += "#" + std::to_string(n.id()) + "=" + std::to_string(n.similarity()) + " ";
  return s;
}

std::string SampleDir() { return std::string(TEST_DATA_DIR) + "/osd_sample"; }

CommandResult RunCli(const std::vector<std::string>& args, std::chrono::seconds timeout) {
  return RunProgram("affordance", args, {}, timeout);
}

CommandResult RunProgram(const std::string& program, const std::vector<std::string>& args,
                         const ProcessInput& input, std::chrono::seconds timeout) {
  TempDir dir;
  std::vector<std::string> argv = {std::string(BIN_DIR) + "/" + program};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = Spawn(argv, dir.File("out"), dir.File("err"), input);
  CommandResult result;
  result.exit_code = WaitPid(pid, timeout);
  if (result.exit_code == -2) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    result.exit_code = -1;
  }
  result.out = ReadFile(dir.File("out"));
  result.err = ReadFile(dir.File("err"));
  return result;
}

Daemon::Daemon(const std::string& dir, const std::string& config_yaml)
    : dir_(dir),
      config_path_(dir + "/affordanced.yaml"),
      store_path_(dir + "/knowledge.db"),
      log_path_(dir + "/affordanced.log"),
      port_(FreeLoopbackPort()) {
  WriteFile(config_path_, config_yaml);
}

Daemon::~Daemon() { Kill(); }

void Daemon::Kill() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

void Daemon::Start(const std::vector<std::string>& extra_args) {
  std::vector<std::string> argv = prefix_;
  for (const std::string& a :
       {std::string(BIN_DIR) + "/affordanced", std::string("--config"), config_path_,
        std::string("--listen"), address(), std::string("--store"), store_path_}) {
    argv.push_back(a);
  }
  argv.insert(argv.end(), extra_args.begin(), extra_args.end());
  // Only what the test asks for of the systemd environment reaches the daemon.
  ProcessInput input;
  for (const char* name : {"NOTIFY_SOCKET", "WATCHDOG_USEC", "WATCHDOG_PID", "JOURNAL_STREAM",
                           "CREDENTIALS_DIRECTORY"})
    input.env[name] = std::nullopt;
  for (const auto& [name, value] : env_) input.env[name] = value;
  pid_ = Spawn(argv, dir_ + "/affordanced.out", log_path_, input);
}

bool Daemon::WaitServing(std::chrono::seconds timeout) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (Health() == "SERVING") return true;
    if (pid_ > 0 && WaitPid(pid_, std::chrono::milliseconds(0)) != -2) {
      pid_ = -1;  // exited
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int Daemon::Stop(std::chrono::seconds timeout) {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  int code = WaitPid(pid_, timeout);
  if (code == -2) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    code = -1;
  }
  pid_ = -1;
  return code;
}

int Daemon::WaitExit(std::chrono::milliseconds timeout) {
  if (pid_ <= 0) return -1;
  const int code = WaitPid(pid_, timeout);
  if (code != -2) pid_ = -1;
  return code;
}

std::string Daemon::log() const { return ReadFile(log_path_); }

std::shared_ptr<grpc::Channel> Daemon::Channel(const client::CredentialOptions& options) const {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(-1);
  std::string error;
  auto channel = client::CreateChannel(address(), options, args, &error);
  if (!channel) throw std::runtime_error(error);
  return channel;
}

void Daemon::Signal(int signal) const {
  if (pid_ > 0) kill(pid_, signal);
}

long Daemon::RssKb() const {
  std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

std::unique_ptr<v1::Affordance::Stub> Daemon::Stub() const {
  return v1::Affordance::NewStub(Channel());
}

std::string Daemon::Health() const {
  auto stub = grpc::health::v1::Health::NewStub(Channel());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) return "ERROR_" + std::to_string(status.error_code());
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
}

CommandResult Daemon::Cli(const std::vector<std::string>& args) const {
  std::vector<std::string> all = {"--server", address()};
  all.insert(all.end(), args.begin(), args.end());
  return RunCli(all);
}

}  // namespace affordance::testing
