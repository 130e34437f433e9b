#include "storage/sqlite_handle.h"

#include <sqlite3.h>

namespace affordance::storage::sqlite {

core::Status ToStatus(int rc, sqlite3* db, const std::string& context) {
  std::string message = context + ": ";
  message += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  switch (rc & 0xFF) {
    case SQLITE_OK:
    case SQLITE_ROW:
    case SQLITE_DONE:
      return core::Status::Ok();
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
    case SQLITE_IOERR:
    case SQLITE_PROTOCOL:
      return core::Unavailable(std::move(message));
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return core::DataLoss(std::move(message));
    case SQLITE_READONLY:
    case SQLITE_CONSTRAINT:
    case SQLITE_PERM:
    case SQLITE_AUTH:
      return core::FailedPrecondition(std::move(message));
    case SQLITE_FULL:
    case SQLITE_NOMEM:
    case SQLITE_TOOBIG:
      return core::ResourceExhausted(std::move(message));
    case SQLITE_CANTOPEN:
      return core::NotFound(std::move(message));
    default:
      return core::Internal(std::move(message));
  }
}

void Database::Closer::operator()(sqlite3* db) const { sqlite3_close_v2(db); }

core::StatusOr<Database> Database::Open(const std::string& path, int flags) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  Database database;
  database.db_.reset(raw);  // owned even on failure: the handle must be closed either way
  if (rc != SQLITE_OK) return ToStatus(rc, raw, "cannot open " + path);
  sqlite3_extended_result_codes(raw, 1);
  return database;
}

core::Status Database::Exec(const std::string& sql) {
  char* error = nullptr;
  const int rc = sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, &error);
  sqlite3_free(error);  // the same text is available from sqlite3_errmsg
  return ToStatus(rc, db_.get(), sql);
}

core::StatusOr<std::int64_t> Database::QueryInt(const std::string& sql) {
  AFF_ASSIGN_OR_RETURN(auto statement, Statement::Prepare(db_.get(), sql));
  AFF_ASSIGN_OR_RETURN(auto row, statement.Step());
  if (!row) return core::NotFound(sql + ": no row");
  return statement.ColumnInt64(0);
}

core::StatusOr<std::string> Database::QueryText(const std::string& sql) {
  AFF_ASSIGN_OR_RETURN(auto statement, Statement::Prepare(db_.get(), sql));
  AFF_ASSIGN_OR_RETURN(auto row, statement.Step());
  if (!row) return core::NotFound(sql + ": no row");
  return std::string(statement.ColumnText(0));
}

void Statement::Finalizer::operator()(sqlite3_stmt* statement) const {
  sqlite3_finalize(statement);
}

core::StatusOr<Statement> Statement::Prepare(sqlite3* db, std::string_view sql) {
  sqlite3_stmt* raw = nullptr;
  const int rc = sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &raw, nullptr);
  Statement statement;
  statement.db_ = db;
  statement.statement_.reset(raw);
  if (rc != SQLITE_OK) return ToStatus(rc, db, "prepare " + std::string(sql));
  if (raw == nullptr) return core::Internal("prepare: no statement in '" + std::string(sql) + "'");
  return statement;
}

core::Status Statement::BindInt64(int index, std::int64_t value) {
  return ToStatus(sqlite3_bind_int64(statement_.get(), index, value), db_, "bind");
}

core::Status Statement::BindText(int index, std::string_view value) {
  return ToStatus(sqlite3_bind_text64(statement_.get(), index, value.data(), value.size(),
                                      SQLITE_TRANSIENT, SQLITE_UTF8),
                  db_, "bind");
}

core::Status Statement::BindBlob(int index, std::string_view bytes) {
  // A zero-length blob must not bind as NULL: pass a valid pointer for empty input.
  static const char kEmpty = 0;
  const char* data = bytes.empty() ? &kEmpty : bytes.data();
  return ToStatus(
      sqlite3_bind_blob64(statement_.get(), index, data, bytes.size(), SQLITE_TRANSIENT), db_,
      "bind");
}

core::Status Statement::BindNull(int index) {
  return ToStatus(sqlite3_bind_null(statement_.get(), index), db_, "bind");
}

core::StatusOr<bool> Statement::Step() {
  const int rc = sqlite3_step(statement_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return ToStatus(rc, db_, sqlite3_sql(statement_.get()));
}

core::Status Statement::Run() {
  ScopedReset reset(*this);
  for (;;) {
    AFF_ASSIGN_OR_RETURN(auto row, Step());
    if (!row) return core::Status::Ok();
  }
}

void Statement::Reset() {
  sqlite3_reset(statement_.get());
  sqlite3_clear_bindings(statement_.get());
}

std::int64_t Statement::ColumnInt64(int column) const {
  return sqlite3_column_int64(statement_.get(), column);
}

std::string_view Statement::ColumnText(int column) const {
  const auto* text = sqlite3_column_text(statement_.get(), column);
  const int size = sqlite3_column_bytes(statement_.get(), column);
  if (text == nullptr) return {};
  return {reinterpret_cast<const char*>(text), static_cast<std::size_t>(size)};
}

std::string_view Statement::ColumnBlob(int column) const {
  const void* blob = sqlite3_column_blob(statement_.get(), column);
  const int size = sqlite3_column_bytes(statement_.get(), column);
  if (blob == nullptr) return {};
  return {static_cast<const char*>(blob), static_cast<std::size_t>(size)};
}

bool Statement::ColumnIsNull(int column) const {
  return sqlite3_column_type(statement_.get(), column) == SQLITE_NULL;
}

core::StatusOr<Transaction> Transaction::BeginImmediate(Database& db) {
  AFF_RETURN_IF_ERROR(db.Exec("BEGIN IMMEDIATE"));
  return Transaction(&db);
}

core::StatusOr<Transaction> Transaction::BeginRead(Database& db) {
  AFF_RETURN_IF_ERROR(db.Exec("BEGIN"));
  return Transaction(&db);
}

Transaction::Transaction(Transaction&& other) noexcept : db_(other.db_) { other.db_ = nullptr; }

Transaction::~Transaction() {
  if (db_ != nullptr && !sqlite3_get_autocommit(db_->get())) {
    (void)db_->Exec("ROLLBACK");  // nothing to report from a destructor; the caller has an error
  }
}

core::Status Transaction::Commit() {
  if (db_ == nullptr) return core::Internal("commit of a finished transaction");
  core::Status status = db_->Exec("COMMIT");
  if (status.ok()) db_ = nullptr;  // on failure the destructor rolls back
  return status;
}

}  // namespace affordance::storage::sqlite
