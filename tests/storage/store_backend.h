#pragma once
// The fixture of the shared storage suite: each test runs once per backend ("sqlite": a file in
// a temporary directory; "postgresql": a fresh database on the process's test server, skipped
// with the reason when PostgreSQL is not installed), with raw SQL on the backing database for
// tampering and inspection.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "storage/knowledge_store.h"
#include "tests/storage/postgres_server.h"
#include "tests/storage/test_util.h"

namespace affordance::storage::testing {

class StoreBackend : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgresql") {
      std::string why_not;
      server_ = PostgresServer::Shared(&why_not);
      if (server_ == nullptr) GTEST_SKIP() << why_not;
      database_ = server_->CreateDatabase();
      ASSERT_FALSE(database_.empty()) << "CREATE DATABASE failed";
      locator_ = server_->Uri(database_);
    } else {
      file_ = std::make_unique<TempDatabase>();
      locator_ = file_->path();
    }
  }

  const std::string& locator() const { return locator_; }
  bool postgres() const { return server_ != nullptr; }

  std::unique_ptr<KnowledgeStore> Open(StoreOptions options = {}) const {
    auto store = KnowledgeStore::Open(locator_, options);
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    return store.ok() ? std::move(store).value() : nullptr;
  }

  // Runs SQL both dialects accept on the backing database, behind the store's back.
  void ExecRaw(const std::string& sql) const {
    if (postgres()) {
      EXPECT_EQ(server_->Exec(database_, sql), "") << sql;
    } else {
      RawDatabase(locator_).Exec(sql);
    }
  }
  long long QueryRaw(const std::string& sql) const {
    return postgres() ? server_->QueryInt(database_, sql) : RawDatabase(locator_).QueryInt(sql);
  }

 private:
  PostgresServer* server_ = nullptr;
  std::string database_;
  std::unique_ptr<TempDatabase> file_;
  std::string locator_;
};

}  // namespace affordance::storage::testing
