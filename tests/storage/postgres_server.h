#pragma once
// A real PostgreSQL 15 server for the storage suites: initdb into a temporary directory, the
// server listening on a Unix socket there only (listen_addresses=''), run as `nobody` when the
// tests run as root, stopped (and the directory removed) when the process exits. Never a system
// service. Tests call Shared() and GTEST_SKIP with its reason when the binaries are absent.
#include <memory>
#include <string>

namespace affordance::storage::testing {

class PostgresServer {
 public:
  // The process's one server, started on first use; null (and `why_not` set) when it cannot be
  // started, e.g. /usr/lib/postgresql/15/bin is absent (scripts/setup installs postgresql-15).
  static PostgresServer* Shared(std::string* why_not);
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
  // Stops the server (immediate shutdown) or starts it again on the same data directory.
  bool Stop();
  bool Start();

 private:
  PostgresServer() = default;
  bool Init(std::string* why_not);
  std::string RunAsOwner(const std::string& command) const;  // "" or the failure

  std::string directory_;  // data/, the socket and the log live here
  bool as_nobody_ = false;
  int databases_ = 0;
};

}  // namespace affordance::storage::testing
