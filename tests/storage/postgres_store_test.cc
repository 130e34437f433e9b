// What only the PostgreSQL backend has: URIs and their redaction, sslmode passed through, the
// statement timeout, the bounded pool, reconnection, a newer schema refused.
#include <gtest/gtest.h>
#include <libpq-fe.h>

#include <thread>

#include "storage/knowledge_store.h"
#include "storage/pg_connection.h"
#include "storage/postgres_locator.h"
#include "storage/postgres_schema.h"
#include "storage/schema.h"
#include "tests/storage/postgres_server.h"
#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::CommitOrDie;
using testing::MakeInstance;
using testing::PostgresServer;
using testing::StorePlan;

// One version number for both backends: PostgreSQL has a step for every SQLite step.
TEST(PostgresSchema, HasAStepForEverySchemaVersion) {
  EXPECT_EQ(PostgresMigrationCount(), CurrentSchemaVersion());
}

TEST(PostgresLocator, RecognisesBothUriPrefixesOnly) {
  EXPECT_TRUE(IsPostgresLocator("postgresql://db.example/kb"));
  EXPECT_TRUE(IsPostgresLocator("postgres:///kb?host=/run/postgresql"));
  EXPECT_FALSE(IsPostgresLocator("/var/lib/affordance/kb.db"));
  EXPECT_FALSE(IsPostgresLocator("postgresql.db"));
}

TEST(PostgresLocator, RedactsThePasswordAndKeepsEverythingElse) {
  EXPECT_EQ(RedactLocator("postgresql://robot:s3cret@db.example:5433/kb?sslmode=verify-full"),
            "postgresql://robot@db.example:5433/kb?sslmode=verify-full");
  EXPECT_EQ(RedactLocator("postgresql://robot@db.example/kb?password=s3cret&sslmode=require"),
            "postgresql://robot@db.example/kb?sslmode=require");
  EXPECT_EQ(RedactLocator("postgres://:p%40ss@host/kb?password=x"), "postgres://@host/kb");
  EXPECT_EQ(RedactLocator("postgresql:///kb?host=/tmp/sock&user=a"),
            "postgresql:///kb?host=/tmp/sock&user=a");
  EXPECT_EQ(RedactLocator("postgresql://host"), "postgresql://host");
}

// Nothing listens on port 1: the error is Unavailable and shows the URI without its password.
TEST(PostgresStore, AnUnreachableServerIsUnavailableWithoutThePassword) {
  StoreOptions options;
  options.connect_timeout_s = 2;
  auto store =
      KnowledgeStore::Open("postgresql://robot:s3cret@127.0.0.1:1/kb?password=also", options);
  ASSERT_EQ(store.status().code(), core::StatusCode::kUnavailable) << store.status().ToString();
  EXPECT_EQ(store.status().message().find("s3cret"), std::string::npos);
  EXPECT_EQ(store.status().message().find("also"), std::string::npos);
  EXPECT_NE(store.status().message().find("postgresql://robot@127.0.0.1:1/kb"), std::string::npos)
      << store.status().message();
}

// sslmode (like every connection parameter) goes from the URI to libpq untouched: libpq itself
// rejects a value it does not know. (On a Unix socket libpq never uses TLS, so the test server
// cannot show a refused sslmode=require.)
TEST(PostgresStore, SslModeFromTheUriReachesLibpq) {
  auto store = KnowledgeStore::Open("postgresql://127.0.0.1:1/kb?sslmode=sometimes");
  ASSERT_EQ(store.status().code(), core::StatusCode::kUnavailable);
  EXPECT_NE(store.status().message().find("sslmode"), std::string::npos)
      << store.status().message();
}

class PostgresOnly : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why_not;
    server_ = PostgresServer::Shared(&why_not);
    if (server_ == nullptr) GTEST_SKIP() << why_not;
    database_ = server_->CreateDatabase();
    ASSERT_FALSE(database_.empty());
  }
  std::unique_ptr<KnowledgeStore> Open(const StoreOptions& options = {}) {
    auto store = KnowledgeStore::Open(server_->Uri(database_), options);
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    return store.ok() ? std::move(store).value() : nullptr;
  }
  PostgresServer* server_ = nullptr;
  std::string database_;
};

TEST_F(PostgresOnly, AnEmptyDatabaseWithoutCreateIsNotFoundAndANewerSchemaIsRefused) {
  StoreOptions existing;
  existing.create_if_missing = false;
  EXPECT_EQ(KnowledgeStore::Open(server_->Uri(database_), existing).status().code(),
            core::StatusCode::kNotFound);
  { ASSERT_NE(Open(), nullptr); }
  EXPECT_TRUE(KnowledgeStore::Open(server_->Uri(database_), existing).ok());
  ASSERT_EQ(server_->Exec(database_, "INSERT INTO schema_versions VALUES(99, 0)"), "");
  auto store = KnowledgeStore::Open(server_->Uri(database_));
  ASSERT_EQ(store.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("database schema v99 is newer than this binary"),
            std::string::npos)
      << store.status().message();
}

TEST_F(PostgresOnly, RefusesAnotherApplicationsInstancesTable) {
  ASSERT_EQ(server_->Exec(database_, "CREATE TABLE instances(id int)"), "");
  auto store = KnowledgeStore::Open(server_->Uri(database_));
  EXPECT_EQ(store.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("not an affordance knowledge base"), std::string::npos);
}

// Another session holds the change head (an open transaction): a commit waits for it, and past
// the statement timeout gives up with DeadlineExceeded, keeping nothing.
TEST_F(PostgresOnly, ACommitBlockedPastTheStatementTimeoutIsDeadlineExceeded) {
  StoreOptions options;
  options.statement_timeout_ms = 200;
  auto store = Open(options);
  ASSERT_NE(store, nullptr);
  PGconn* holder = PQconnectdb(server_->Uri(database_).c_str());
  ASSERT_EQ(PQstatus(holder), CONNECTION_OK);
  PQclear(PQexec(holder, "BEGIN"));
  PQclear(PQexec(holder, "UPDATE change_head SET seq = seq WHERE id = 1"));
  auto id = store->CommitTeach(StorePlan(), MakeInstance(1, {"graspable"}), {}, {});
  EXPECT_EQ(id.status().code(), core::StatusCode::kDeadlineExceeded) << id.status().ToString();
  PQclear(PQexec(holder, "ROLLBACK"));
  PQfinish(holder);
  EXPECT_EQ(store->Count().value(), 0);
  EXPECT_GT(CommitOrDie(*store, MakeInstance(1, {"graspable"})), 0);  // the pool recovered
}

// Eight threads share a store of at most two connections: all succeed, two connections at most.
TEST_F(PostgresOnly, ThePoolNeverOpensMoreThanMaxConnections) {
  StoreOptions options;
  options.max_connections = 2;
  auto store = Open(options);
  ASSERT_NE(store, nullptr);
  CommitOrDie(*store, MakeInstance(1, {"graspable"}));
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  std::atomic<long long> peak{0};
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 5; ++i) {
        if (!store->LoadAll().ok()) ++failures;
        const long long open = server_->QueryInt(
            database_,
            "SELECT count(*) FROM pg_stat_activity WHERE application_name = 'affordance' AND "
            "datname = current_database()");
        long long seen = peak.load();
        while (open > seen && !peak.compare_exchange_weak(seen, open)) {
        }
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_GE(peak.load(), 1);
  EXPECT_LE(peak.load(), 2);
}

// A restart of the server breaks every pooled connection: the next calls reconnect.
TEST_F(PostgresOnly, ReconnectsAfterTheServerRestarts) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  CommitOrDie(*store, MakeInstance(1, {"graspable"}));
  ASSERT_TRUE(server_->Stop());
  EXPECT_EQ(store->Count().status().code(), core::StatusCode::kUnavailable);
  EXPECT_EQ(store->CommitTeach(StorePlan(), MakeInstance(2, {"a"}), {}, {}).status().code(),
            core::StatusCode::kUnavailable);
  ASSERT_TRUE(server_->Start());
  core::StatusOr<std::int64_t> count = core::Unavailable("not tried");
  for (int attempt = 0; attempt < 3 && !count.ok(); ++attempt) count = store->Count();
  ASSERT_TRUE(count.ok()) << count.status().ToString();
  EXPECT_EQ(*count, 1);
  EXPECT_GT(CommitOrDie(*store, MakeInstance(3, {"graspable"})), 0);
}

// A cursor's rows come in pages of at most the size asked, every row once and in order, with
// the query's parameters bound; a failing page handler stops the walk with its error.
TEST_F(PostgresOnly, ForEachPageWalksAResultInPages) {
  auto connection = pg::Connection::Connect(server_->Uri(database_), "test", 5, "");
  ASSERT_TRUE(connection.ok()) << connection.status().ToString();
  pg::Connection& c = **connection;
  ASSERT_TRUE(c.Run("BEGIN").ok());
  std::vector<int> sizes;
  std::vector<std::int64_t> values;
  const auto collect = [&](const pg::Result& rows) {
    sizes.push_back(rows.rows());
    for (int r = 0; r < rows.rows(); ++r) values.push_back(rows.Int64(r, 0));
    return core::Status::Ok();
  };
  ASSERT_TRUE(
      c.ForEachPage("SELECT generate_series(1, $1::bigint)::bigint", {pg::Int(10)}, 3, collect)
          .ok());
  EXPECT_EQ(sizes, (std::vector<int>{3, 3, 3, 1}));
  std::vector<std::int64_t> expected(10);
  for (int i = 0; i < 10; ++i) expected[i] = i + 1;
  EXPECT_EQ(values, expected);

  const core::Status stopped =
      c.ForEachPage("SELECT generate_series(1, 10)::bigint", {}, 4,
                    [](const pg::Result&) { return core::DataLoss("bad page"); });
  EXPECT_EQ(stopped.code(), core::StatusCode::kDataLoss);
  ASSERT_TRUE(c.Run("ROLLBACK").ok());
}

}  // namespace
}  // namespace affordance::storage
