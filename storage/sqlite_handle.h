#pragma once
// Small RAII wrappers over SQLite's C API, private to storage/: a connection, a prepared
// statement and a transaction. Errors are returned as core::Status (see ToStatus for the map).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "core/status.h"

struct sqlite3;
struct sqlite3_stmt;

namespace affordance::storage::sqlite {

// SQLITE_BUSY/LOCKED -> Unavailable, CORRUPT/NOTADB -> DataLoss, READONLY/CONSTRAINT ->
// FailedPrecondition, FULL/NOMEM -> ResourceExhausted, CANTOPEN -> NotFound, IOERR ->
// Unavailable, anything else -> Internal. The message is "<context>: <sqlite message>".
core::Status ToStatus(int rc, sqlite3* db, const std::string& context);

class Database {
 public:
  // flags are SQLITE_OPEN_* flags. Extended result codes are enabled.
  static core::StatusOr<Database> Open(const std::string& path, int flags);
  Database() = default;

  sqlite3* get() const { return db_.get(); }
  // Runs one or more statements that return no rows (or whose rows are ignored).
  core::Status Exec(const std::string& sql);
  // The first column of the first row (e.g. a PRAGMA); NotFound when there is no row.
  core::StatusOr<std::int64_t> QueryInt(const std::string& sql);
  core::StatusOr<std::string> QueryText(const std::string& sql);

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  std::unique_ptr<sqlite3, Closer> db_;
};

class Statement {
 public:
  static core::StatusOr<Statement> Prepare(sqlite3* db, std::string_view sql);
  Statement() = default;

  // Parameter indices start at 1, as in SQLite. Text and blobs are copied (SQLITE_TRANSIENT).
  core::Status BindInt64(int index, std::int64_t value);
  core::Status BindText(int index, std::string_view value);
  core::Status BindBlob(int index, std::string_view bytes);
  core::Status BindNull(int index);

  // true when a row is available, false when done.
  core::StatusOr<bool> Step();
  // Steps to completion (rows ignored), then resets.
  core::Status Run();
  // Resets and clears the bindings, ending any read the statement holds open.
  void Reset();

  std::int64_t ColumnInt64(int column) const;
  std::string_view ColumnText(int column) const;  // valid until the next Step/Reset
  std::string_view ColumnBlob(int column) const;  // valid until the next Step/Reset
  bool ColumnIsNull(int column) const;

 private:
  struct Finalizer {
    void operator()(sqlite3_stmt* statement) const;
  };
  sqlite3* db_ = nullptr;
  std::unique_ptr<sqlite3_stmt, Finalizer> statement_;
};

// Resets a statement when the scope ends, whatever path leaves it.
class ScopedReset {
 public:
  explicit ScopedReset(Statement& statement) : statement_(statement) {}
  ~ScopedReset() { statement_.Reset(); }
  ScopedReset(const ScopedReset&) = delete;
  ScopedReset& operator=(const ScopedReset&) = delete;

 private:
  Statement& statement_;
};

// A transaction rolled back on destruction unless committed.
class Transaction {
 public:
  // "BEGIN IMMEDIATE" for writes (takes the write lock up front, waiting up to busy_timeout),
  // "BEGIN" for a consistent multi-statement read.
  static core::StatusOr<Transaction> BeginImmediate(Database& db);
  static core::StatusOr<Transaction> BeginRead(Database& db);
  Transaction(Transaction&& other) noexcept;
  Transaction& operator=(Transaction&&) = delete;
  Transaction(const Transaction&) = delete;
  ~Transaction();

  core::Status Commit();

 private:
  explicit Transaction(Database* db) : db_(db) {}
  Database* db_;  // not owned; null once committed, rolled back or moved from
};

}  // namespace affordance::storage::sqlite
