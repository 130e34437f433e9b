// TLS to the server: a PostgreSQL 15 of the test's own with ssl=on and a certificate made by
// `openssl req` at test time (tests/storage/postgres_server.h StartWithTls). sslmode comes from
// the URI: require connects over TLS; verify-full checks the certificate against sslrootcert,
// and a wrong root is refused with a message that names the cause and never the password.
#include <gtest/gtest.h>
#include <libpq-fe.h>

#include "storage/knowledge_store.h"
#include "tests/storage/postgres_server.h"
#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

constexpr const char* kPassword = "n0t-shown";

class PostgresTls : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = testing::PostgresServer::StartWithTls(&why_not_); }
  static void TearDownTestSuite() { server_.reset(); }
  void SetUp() override {
    if (server_ == nullptr) GTEST_SKIP() << why_not_;
    database_ = server_->CreateDatabase();
    ASSERT_FALSE(database_.empty());
  }
  std::string Uri(const std::string& params) const {
    return server_->TcpUri(database_, kPassword, params);
  }

  static std::unique_ptr<testing::PostgresServer> server_;
  static std::string why_not_;
  std::string database_;
};
std::unique_ptr<testing::PostgresServer> PostgresTls::server_;
std::string PostgresTls::why_not_;

TEST_F(PostgresTls, RequireConnectsOverTlsAndTheStoreWorks) {
  const std::string uri = Uri("sslmode=require");
  auto store = KnowledgeStore::Open(uri);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  const auto id = testing::CommitOrDie(**store, testing::MakeInstance(1, {"graspable"}));
  auto loaded = (*store)->Get(id);
  ASSERT_TRUE(loaded.ok() && loaded->has_value());
  EXPECT_EQ((*store)->locator().find(kPassword), std::string::npos) << (*store)->locator();

  // The same URI's session is a TLS one (libpq's own view of it).
  PGconn* connection = PQconnectdb(uri.c_str());
  ASSERT_EQ(PQstatus(connection), CONNECTION_OK) << PQerrorMessage(connection);
  EXPECT_EQ(PQsslInUse(connection), 1);
  PQfinish(connection);

  // Without TLS the same server answers too, but not over TLS.
  PGconn* plain = PQconnectdb(Uri("sslmode=disable").c_str());
  ASSERT_EQ(PQstatus(plain), CONNECTION_OK);
  EXPECT_EQ(PQsslInUse(plain), 0);
  PQfinish(plain);
}

TEST_F(PostgresTls, VerifyFullAcceptsTheRightRootAndRefusesAWrongOne) {
  auto verified =
      KnowledgeStore::Open(Uri("sslmode=verify-full&sslrootcert=" + server_->certificate()));
  ASSERT_TRUE(verified.ok()) << verified.status().ToString();

  const std::string stranger = server_->MakeStrangerCertificate();
  ASSERT_FALSE(stranger.empty()) << "openssl req failed";
  StoreOptions options;
  options.connect_timeout_s = 5;
  auto refused = KnowledgeStore::Open(Uri("sslmode=verify-full&sslrootcert=" + stranger), options);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), core::StatusCode::kUnavailable) << refused.status().ToString();
  const std::string& message = refused.status().message();
  EXPECT_NE(message.find("certificate verify failed"), std::string::npos) << message;
  EXPECT_NE(message.find("postgresql://affordance@127.0.0.1:"), std::string::npos) << message;
  EXPECT_EQ(message.find(kPassword), std::string::npos) << message;
}

}  // namespace
}  // namespace affordance::storage
