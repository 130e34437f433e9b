#pragma once
// A real PostgreSQL 15 server for the storage suites: initdb into a temporary directory, the
// server listening on a Unix socket there only (listen_addresses=''), run as `nobody` when the
// tests run as root, stopped (and the directory removed) when the process exits. Never a system
// service, and never outliving the test process (a watchdog stops it when the process is gone).
// Tests call Shared() and GTEST_SKIP with its reason when the binaries are absent.
#include <memory>
#include <string>

namespace affordance::storage::testing {

class PostgresServer {
 public:
  // The process's one server, started on first use; null (and `why_not` set) when it cannot be
  // started, e.g. /usr/lib/postgresql/15/bin is absent (scripts/setup installs postgresql-15).
  static PostgresServer* Shared(std::string* why_not);
  // A server of its own (not Shared) that also listens on 127.0.0.1 with ssl=on, its certificate
  // self-signed for 127.0.0.1 by `openssl req` when it starts; null (and `why_not` set) when
  // PostgreSQL 15 or openssl is absent. libpq never uses TLS on a Unix socket, hence TCP.
  static std::unique_ptr<PostgresServer> StartWithTls(std::string* why_not);
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // Creates a fresh, empty database and answers its name ("" on failure).
  std::string CreateDatabase();
  // The URI of database `name` on this server.
  std::string Uri(const std::string& name) const;
  // Runs one SQL command as the superuser on database `name` (tampering, CREATE DATABASE);
  // returns libpq's error message, empty on success.
  std::string Exec(const std::string& name, const std::string& sql) const;
  // The first column of the first row of a query, or -1.
  long long QueryInt(const std::string& name, const std::string& sql) const;
  // A TLS server's URI over TCP: postgresql://affordance:PASSWORD@127.0.0.1:PORT/NAME?PARAMS
  // (its authentication is trust: the password is only there to be kept out of messages).
  std::string TcpUri(const std::string& name, const std::string& password,
                     const std::string& params) const;
  // A TLS server's certificate (its own root), and a self-signed one made for the same name
  // with another key (a wrong root); "" when openssl failed.
  std::string certificate() const { return directory_ + "/data/server.crt"; }
  std::string MakeStrangerCertificate() const;
  // Stops the server (immediate shutdown) or starts it again on the same data directory.
  bool Stop();
  bool Start();

 private:
  PostgresServer() = default;
  bool Init(std::string* why_not, bool tls = false);
  // `openssl req` writing a self-signed key and certificate for 127.0.0.1 ("" or the failure).
  std::string SelfSign(const std::string& key, const std::string& certificate) const;
  std::string RunAsOwner(const std::string& command) const;  // "" or the failure
  // Stops the server and removes its directory once this process is gone, however it ended
  // (a crash or a kill skips the destructor).
  void StartWatchdog() const;

  std::string directory_;  // data/, the socket and the log live here
  bool as_nobody_ = false;
  int tls_port_ = 0;  // 0: Unix socket only
  int databases_ = 0;
};

}  // namespace affordance::storage::testing
