#include "tests/storage/postgres_server.h"

#include <arpa/inet.h>
#include <libpq-fe.h>
#include <netinet/in.h>
#include <pwd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

namespace affordance::storage::testing {
namespace {

constexpr const char* kBin = "/usr/lib/postgresql/15/bin";
constexpr const char* kSuperuser = "affordance";

// A TCP port on 127.0.0.1 nothing listens on now (0 when none could be found).
int FreeTcpPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return 0;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
    port = ntohs(address.sin_port);
  }
  ::close(fd);
  return port;
}

}  // namespace

PostgresServer* PostgresServer::Shared(std::string* why_not) {
  static std::once_flag once;
  static std::unique_ptr<PostgresServer> server;
  static std::string failure;
  std::call_once(once, [] {
    std::unique_ptr<PostgresServer> candidate(new PostgresServer());
    if (candidate->Init(&failure)) server = std::move(candidate);
  });
  if (server == nullptr && why_not != nullptr) *why_not = failure;
  return server.get();
}

std::unique_ptr<PostgresServer> PostgresServer::StartWithTls(std::string* why_not) {
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) {
    *why_not = "openssl is not installed (scripts/setup installs it)";
    return nullptr;
  }
  std::unique_ptr<PostgresServer> server(new PostgresServer());
  if (!server->Init(why_not, /*tls=*/true)) return nullptr;
  return server;
}

std::string PostgresServer::SelfSign(const std::string& key, const std::string& certificate) const {
  return RunAsOwner(
      "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=127.0.0.1 "
      "-addext subjectAltName=IP:127.0.0.1 -keyout " +
      key + " -out " + certificate + " >>" + directory_ + "/openssl.log 2>&1 && chmod 600 " + key);
}

std::string PostgresServer::MakeStrangerCertificate() const {
  const std::string certificate = directory_ + "/stranger.crt";
  return SelfSign(directory_ + "/stranger.key", certificate).empty() ? certificate : "";
}

std::string PostgresServer::TcpUri(const std::string& name, const std::string& password,
                                   const std::string& params) const {
  return std::string("postgresql://") + kSuperuser + ":" + password +
         "@127.0.0.1:" + std::to_string(tls_port_) + "/" + name + "?" + params;
}

bool PostgresServer::Init(std::string* why_not, bool tls) {
  if (::access((std::string(kBin) + "/initdb").c_str(), X_OK) != 0) {
    *why_not = std::string("PostgreSQL 15 is not installed (no ") + kBin +
               "/initdb); scripts/setup installs postgresql-15";
    return false;
  }
  char pattern[] = "/tmp/affordance-pg-XXXXXX";
  if (::mkdtemp(pattern) == nullptr) {
    *why_not = "mkdtemp failed";
    return false;
  }
  directory_ = pattern;
  as_nobody_ = ::geteuid() == 0;  // initdb and postgres refuse to run as root
  if (as_nobody_) {
    const passwd* nobody = ::getpwnam("nobody");
    if (nobody == nullptr || ::chown(directory_.c_str(), nobody->pw_uid, nobody->pw_gid) != 0) {
      *why_not = "cannot hand " + directory_ + " to the user nobody";
      return false;
    }
  }
  ::chmod(directory_.c_str(), 0700);
  std::string failure =
      RunAsOwner(std::string(kBin) + "/initdb -D " + directory_ + "/data -U " + kSuperuser +
                 " --auth=trust --encoding=UTF8 --no-sync >" + directory_ + "/initdb.log 2>&1");
  if (failure.empty() && tls) {
    tls_port_ = FreeTcpPort();
    if (tls_port_ == 0) failure = "no free TCP port on 127.0.0.1";
    if (failure.empty()) failure = SelfSign(directory_ + "/data/server.key", certificate());
  }
  if (failure.empty() && !Start())
    failure = "the server did not start (see " + directory_ + "/log)";
  if (failure.empty()) StartWatchdog();
  if (!failure.empty()) {
    *why_not = "cannot start a test PostgreSQL server: " + failure;
    return false;
  }
  return true;
}

void PostgresServer::StartWatchdog() const {
  // Detached, every descriptor closed (ctest waits for whoever holds the test's output).
  const std::string pid = std::to_string(::getpid());
  RunAsOwner("(while [ -d /proc/" + pid + " ]; do sleep 1; done; " + kBin + "/pg_ctl -D " +
             directory_ + "/data -s -m immediate stop; rm -rf " + directory_ +
             ") </dev/null >/dev/null 2>&1 &");
}

bool PostgresServer::Start() {
  // fsync off: a test server's data need not survive the machine, and commits get much faster.
  const std::string listen =
      tls_port_ == 0 ? std::string(" -c listen_addresses=''")
                     : " -c listen_addresses=127.0.0.1 -p " + std::to_string(tls_port_) +
                           " -c ssl=on -c ssl_cert_file=server.crt -c ssl_key_file=server.key";
  return RunAsOwner(std::string(kBin) + "/pg_ctl -D " + directory_ + "/data -l " + directory_ +
                    "/log -w -s -o \"-k " + directory_ + listen +
                    " -c fsync=off -c full_page_writes=off -c max_connections=100\" start")
      .empty();
}

bool PostgresServer::Stop() {
  return RunAsOwner(std::string(kBin) + "/pg_ctl -D " + directory_ +
                    "/data -w -s -m immediate stop")
      .empty();
}

PostgresServer::~PostgresServer() {
  Stop();
  std::error_code ignored;
  std::filesystem::remove_all(directory_, ignored);
}

std::string PostgresServer::RunAsOwner(const std::string& command) const {
  std::string line = command;
  if (as_nobody_) {  // sh -c '<command>', each ' of the command written '\''
    line = "setpriv --reuid=nobody --regid=nogroup --clear-groups sh -c '";
    for (char c : command) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += "'";
  }
  const int rc = std::system(line.c_str());
  return rc == 0 ? "" : "'" + command + "' failed (" + std::to_string(rc) + ")";
}

std::string PostgresServer::Uri(const std::string& name) const {
  const std::string port = tls_port_ == 0 ? "" : "&port=" + std::to_string(tls_port_);
  return "postgresql:///" + name + "?host=" + directory_ + "&user=" + kSuperuser + port;
}

std::string PostgresServer::Exec(const std::string& name, const std::string& sql) const {
  PGconn* connection = PQconnectdb(Uri(name).c_str());
  std::string error;
  if (PQstatus(connection) != CONNECTION_OK) {
    error = PQerrorMessage(connection);
  } else {
    PGresult* result = PQexec(connection, sql.c_str());
    const ExecStatusType status = PQresultStatus(result);
    if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) {
      error = PQresultErrorMessage(result);
    }
    PQclear(result);
  }
  PQfinish(connection);
  return error;
}

long long PostgresServer::QueryInt(const std::string& name, const std::string& sql) const {
  PGconn* connection = PQconnectdb(Uri(name).c_str());
  long long value = -1;
  if (PQstatus(connection) == CONNECTION_OK) {
    PGresult* result = PQexec(connection, sql.c_str());
    if (PQresultStatus(result) == PGRES_TUPLES_OK && PQntuples(result) > 0 &&
        !PQgetisnull(result, 0, 0)) {
      value = std::atoll(PQgetvalue(result, 0, 0));
    }
    PQclear(result);
  }
  PQfinish(connection);
  return value;
}

std::string PostgresServer::CreateDatabase() {
  const std::string name = "kb_" + std::to_string(::getpid()) + "_" + std::to_string(databases_++);
  const std::string error = Exec("postgres", "CREATE DATABASE " + name);
  return error.empty() ? name : "";
}

}  // namespace affordance::storage::testing
