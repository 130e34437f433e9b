#include "storage/pg_connection.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace affordance::storage::pg {
namespace {

// OIDs of the built-in types read as integers (src/include/catalog/pg_type.dat).
constexpr Oid kBoolOid = 16, kInt8Oid = 20, kInt2Oid = 21, kInt4Oid = 23;

std::uint64_t BigEndian(const char* bytes, int size) {
  std::uint64_t value = 0;
  for (int i = 0; i < size; ++i) value = (value << 8) | static_cast<unsigned char>(bytes[i]);
  return value;
}

std::string TrimmedMessage(const char* message) {
  std::string text = message != nullptr ? message : "";
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

Param Text(std::string_view value) { return {std::string(value), false}; }
Param Int(std::int64_t value) { return {std::to_string(value), false}; }
Param Bytes(std::string_view value) { return {std::string(value), true}; }

core::Status ToStatus(const PGresult* result, PGconn* connection, const std::string& context) {
  const char* state = result != nullptr ? PQresultErrorField(result, PG_DIAG_SQLSTATE) : nullptr;
  const std::string message =
      context + ": " +
      TrimmedMessage(result != nullptr ? PQresultErrorMessage(result) : PQerrorMessage(connection));
  if (state == nullptr || PQstatus(connection) != CONNECTION_OK) {
    return core::Unavailable(message);  // no answer from the server: the connection is gone
  }
  const std::string_view code(state);
  if (code == "57014") return core::DeadlineExceeded(message);
  if (code.substr(0, 2) == "08" || code == "40001" || code == "40P01" || code == "55P03" ||
      code.substr(0, 3) == "57P") {
    return core::Unavailable(message);
  }
  if (code.substr(0, 2) == "23" || code == "25006") return core::FailedPrecondition(message);
  if (code.substr(0, 2) == "53") return core::ResourceExhausted(message);
  return core::Internal(message);
}

std::int64_t Result::Int64(int row, int column) const {
  const char* bytes = PQgetvalue(result_.get(), row, column);
  switch (PQftype(result_.get(), column)) {
    case kInt8Oid:
      return static_cast<std::int64_t>(BigEndian(bytes, 8));
    case kInt4Oid:
      return static_cast<std::int32_t>(BigEndian(bytes, 4));
    case kInt2Oid:
      return static_cast<std::int16_t>(BigEndian(bytes, 2));
    case kBoolOid:
      return bytes[0] != 0;
    default:
      return 0;  // a query bug: every integer column read is one of the above
  }
}

std::string_view Result::Bytes(int row, int column) const {
  return {PQgetvalue(result_.get(), row, column),
          static_cast<std::size_t>(PQgetlength(result_.get(), row, column))};
}

int Result::Affected() const {
  const char* tuples = PQcmdTuples(result_.get());
  return tuples != nullptr && *tuples != '\0' ? std::atoi(tuples) : 0;
}

core::StatusOr<std::unique_ptr<Connection>> Connection::Connect(const std::string& uri,
                                                                const std::string& shown,
                                                                int connect_timeout_s,
                                                                const std::string& setup) {
  // Keywords before "dbname" are defaults: the URI's own values (expanded from dbname) win.
  const std::string timeout = std::to_string(connect_timeout_s);
  const char* keywords[] = {"connect_timeout", "application_name", "dbname", nullptr};
  const char* values[] = {timeout.c_str(), "affordance", uri.c_str(), nullptr};
  PGconn* raw = PQconnectdbParams(keywords, values, /*expand_dbname=*/1);
  if (raw == nullptr) return core::ResourceExhausted("connect " + shown + ": out of memory");
  std::unique_ptr<Connection> connection(new Connection(raw));
  if (PQstatus(raw) != CONNECTION_OK) {
    return core::Unavailable("connect " + shown + ": " + TrimmedMessage(PQerrorMessage(raw)));
  }
  if (!setup.empty()) AFF_RETURN_IF_ERROR(connection->RunScript(setup));
  return connection;
}

bool Connection::healthy() const {
  return PQstatus(connection_) == CONNECTION_OK && PQtransactionStatus(connection_) == PQTRANS_IDLE;
}

core::StatusOr<Result> Connection::Exec(const std::string& sql, const std::vector<Param>& params) {
  std::vector<const char*> values;
  std::vector<int> lengths, formats;
  for (const Param& p : params) {
    values.push_back(p.value.data());
    lengths.push_back(static_cast<int>(p.value.size()));
    formats.push_back(p.binary ? 1 : 0);
  }
  Result result(PQexecParams(connection_, sql.c_str(), static_cast<int>(params.size()), nullptr,
                             values.data(), lengths.data(), formats.data(), /*resultFormat=*/1));
  const ExecStatusType status = PQresultStatus(result.get());
  if (result.get() == nullptr || (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK)) {
    return ToStatus(result.get(), connection_, sql.substr(0, sql.find_first_of("(\n")));
  }
  return result;
}

core::Status Connection::Run(const std::string& sql, const std::vector<Param>& params) {
  auto result = Exec(sql, params);
  return result.ok() ? core::Status::Ok() : result.status();
}

core::StatusOr<std::int64_t> Connection::QueryInt(const std::string& sql,
                                                  const std::vector<Param>& params) {
  AFF_ASSIGN_OR_RETURN(auto result, Exec(sql, params));
  if (result.rows() == 0 || result.IsNull(0, 0)) return core::NotFound("no row: " + sql);
  return result.Int64(0, 0);
}

core::Status Connection::RunScript(const std::string& sql) {
  Result result(PQexec(connection_, sql.c_str()));
  const ExecStatusType status = PQresultStatus(result.get());
  if (result.get() == nullptr || (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK)) {
    return ToStatus(result.get(), connection_, "script");
  }
  return core::Status::Ok();
}

core::StatusOr<Transaction> Transaction::Begin(Connection& connection, const char* begin) {
  AFF_RETURN_IF_ERROR(connection.Run(begin));
  return Transaction(&connection);
}

Transaction::~Transaction() {
  if (connection_ != nullptr) PQclear(PQexec(connection_->get(), "ROLLBACK"));
}

core::Status Transaction::Commit() {
  Connection* connection = connection_;
  connection_ = nullptr;
  // A lost connection here leaves the outcome unknown: Unavailable, never acknowledged.
  return connection->Run("COMMIT");
}

Pool::Pool(std::string uri, std::string shown, int max_connections, int wait_ms,
           int connect_timeout_s, std::string setup)
    : uri_(std::move(uri)),
      shown_(std::move(shown)),
      setup_(std::move(setup)),
      max_connections_(std::max(1, max_connections)),
      wait_ms_(wait_ms > 0 ? wait_ms : 30000),
      connect_timeout_s_(connect_timeout_s) {}

Pool::~Pool() = default;

core::StatusOr<Pool::Lease> Pool::Acquire() {
  std::unique_lock<std::mutex> lock(mu_);
  const bool free = returned_.wait_for(lock, std::chrono::milliseconds(wait_ms_), [this] {
    return !idle_.empty() || open_ < max_connections_;
  });
  if (!free) {
    return core::Unavailable(shown_ + ": all " + std::to_string(max_connections_) +
                             " connections busy for " + std::to_string(wait_ms_) + " ms");
  }
  if (!idle_.empty()) {
    std::unique_ptr<Connection> connection = std::move(idle_.back());
    idle_.pop_back();
    return Lease(this, std::move(connection));
  }
  ++open_;  // reserved while connecting outside the lock
  lock.unlock();
  auto connection = Connection::Connect(uri_, shown_, connect_timeout_s_, setup_);
  if (!connection.ok()) {
    lock.lock();
    --open_;
    returned_.notify_one();
    return connection.status();
  }
  return Lease(this, std::move(connection).value());
}

void Pool::Return(std::unique_ptr<Connection> connection) {
  const bool reusable = connection->healthy();
  if (!reusable) connection.reset();  // closed before taking the lock
  std::lock_guard<std::mutex> lock(mu_);
  if (reusable) {
    idle_.push_back(std::move(connection));
  } else {
    --open_;
  }
  returned_.notify_one();
}

}  // namespace affordance::storage::pg
