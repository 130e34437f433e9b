#pragma once
// Small RAII wrappers over libpq, private to storage/: a connection, a result, a transaction and
// a bounded pool. Queries use the extended protocol with binary results; parameters are text
// (numbers, strings) or binary (bytea). Errors are core::Status (see ToStatus for the map), and
// their messages name the store by its redacted locator, never the password.
#include <libpq-fe.h>

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"

namespace affordance::storage::pg {

// One query parameter.
struct Param {
  std::string value;
  bool binary = false;  // bytea
};
Param Text(std::string_view value);
Param Int(std::int64_t value);
Param Bytes(std::string_view value);

// SQLSTATE class 08 and a lost connection -> Unavailable, 57014 (statement timeout) ->
// DeadlineExceeded, 40001/40P01 (serialisation, deadlock) and 55P03 (lock) -> Unavailable, 23
// (constraint) and 25006 (read-only) -> FailedPrecondition, 53 (resources) ->
// ResourceExhausted, anything else -> Internal. The message is "<context>: <server message>".
core::Status ToStatus(const PGresult* result, PGconn* connection, const std::string& context);

class Result {
 public:
  Result() = default;
  explicit Result(PGresult* result) : result_(result) {}
  const PGresult* get() const { return result_.get(); }
  int rows() const { return PQntuples(result_.get()); }
  bool IsNull(int row, int column) const { return PQgetisnull(result_.get(), row, column) != 0; }
  // An int2/int4/int8/bool column (binary results).
  std::int64_t Int64(int row, int column) const;
  // A text or bytea column's bytes, valid while the Result lives.
  std::string_view Bytes(int row, int column) const;
  // Rows a command changed (UPDATE, DELETE, INSERT).
  int Affected() const;

 private:
  struct Clearer {
    void operator()(PGresult* result) const { PQclear(result); }
  };
  std::unique_ptr<PGresult, Clearer> result_;
};

class Connection {
 public:
  // Connects with `uri` (libpq parses it, and reads PGPASSFILE/~/.pgpass/PGPASSWORD itself) and
  // runs `setup` (SET statements). `shown` is the redacted locator for messages.
  static core::StatusOr<std::unique_ptr<Connection>> Connect(const std::string& uri,
                                                             const std::string& shown,
                                                             int connect_timeout_s,
                                                             const std::string& setup);
  ~Connection() { PQfinish(connection_); }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  PGconn* get() const { return connection_; }
  bool healthy() const;  // connected and outside any transaction
  core::StatusOr<Result> Exec(const std::string& sql, const std::vector<Param>& params = {});
  // Runs a query through a cursor inside the caller's transaction and hands `fn` its rows at
  // most `page` at a time (binary results, like Exec), so that a large result (every blob of a
  // base) is never held whole; stops at fn's first error.
  core::Status ForEachPage(const std::string& sql, const std::vector<Param>& params, int page,
                           const std::function<core::Status(const Result&)>& fn);
  core::Status Run(const std::string& sql, const std::vector<Param>& params = {});
  // The first column of the first row; NotFound when there is no row.
  core::StatusOr<std::int64_t> QueryInt(const std::string& sql,
                                        const std::vector<Param>& params = {});
  // Runs several statements without parameters (simple protocol).
  core::Status RunScript(const std::string& sql);

 private:
  explicit Connection(PGconn* connection) : connection_(connection) {}
  PGconn* connection_;
};

// A transaction rolled back on destruction unless committed.
class Transaction {
 public:
  // `begin` is e.g. "BEGIN" or "BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY".
  static core::StatusOr<Transaction> Begin(Connection& connection, const char* begin = "BEGIN");
  Transaction(Transaction&& other) noexcept : connection_(other.connection_) {
    other.connection_ = nullptr;
  }
  Transaction& operator=(Transaction&&) = delete;
  ~Transaction();
  core::Status Commit();

 private:
  explicit Transaction(Connection* connection) : connection_(connection) {}
  Connection* connection_;  // not owned; null once committed, rolled back or moved from
};

// At most `max_connections` connections; Acquire reuses an idle one, opens a new one below the
// bound, or waits up to `wait_ms` for one to be returned (then Unavailable). A connection
// returned broken or inside a transaction is closed rather than reused.
class Pool {
 public:
  Pool(std::string uri, std::string shown, int max_connections, int wait_ms, int connect_timeout_s,
       std::string setup);
  ~Pool();

  class Lease {
   public:
    Lease(Pool* pool, std::unique_ptr<Connection> connection)
        : pool_(pool), connection_(std::move(connection)) {}
    Lease(Lease&&) = default;
    Lease& operator=(Lease&&) = delete;
    ~Lease() {
      if (connection_) pool_->Return(std::move(connection_));
    }
    Connection& operator*() const { return *connection_; }
    Connection* operator->() const { return connection_.get(); }

   private:
    Pool* pool_;
    std::unique_ptr<Connection> connection_;
  };
  core::StatusOr<Lease> Acquire();
  const std::string& shown() const { return shown_; }

 private:
  void Return(std::unique_ptr<Connection> connection);

  const std::string uri_, shown_, setup_;
  const int max_connections_, wait_ms_, connect_timeout_s_;
  std::mutex mu_;
  std::condition_variable returned_;
  std::vector<std::unique_ptr<Connection>> idle_;
  int open_ = 0;  // idle plus leased
};

}  // namespace affordance::storage::pg
