// affordance-admin migrate: SQLite -> PostgreSQL -> SQLite gives back the same instances (ids,
// checksums), learner state and markers; a non-empty target is refused and left unchanged.
#include "admin/migrate.h"

#include <gtest/gtest.h>

#include "storage/stored_instance.h"
#include "tests/storage/postgres_server.h"
#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::CommitOrDie;
using testing::MakeInstance;
using testing::PostgresServer;
using testing::StorePlan;
using testing::TempDatabase;

TEST(Migrate, RoundTripsSqliteThroughPostgresqlKeepingIdsAndChecksums) {
  std::string why_not;
  PostgresServer* server = PostgresServer::Shared(&why_not);
  if (server == nullptr) GTEST_SKIP() << why_not;
  const std::string database = server->CreateDatabase();
  ASSERT_FALSE(database.empty());
  const std::string uri = server->Uri(database);

  TempDatabase original, back;
  std::vector<core::InstanceId> ids;
  {
    auto store = KnowledgeStore::Open(original.path());
    ASSERT_TRUE(store.ok());
    LearnerState state;
    state.class_counts[{"graspable"}] = 3;
    state.taught = 5;
    for (unsigned i = 0; i < 5; ++i) {
      InstanceMetadata metadata{"object-" + std::to_string(i), "test", "", 0, ""};
      ids.push_back(CommitOrDie(**store, MakeInstance(i, {i % 2 ? "graspable" : "pushable"}, 80),
                                StorePlan(static_cast<int>(i), 0), metadata, state));
    }
    ASSERT_EQ((*store)->Remove({ids[1]}).value(), 1);
    ids.erase(ids.begin() + 1);
    ASSERT_TRUE((*store)->PutTaughtCloud(ids[0], std::string("taught\0cloud", 12)).ok());
    ASSERT_TRUE((*store)->SetMarker("seed", "done").ok());
  }

  auto there = admin::MigrateStore(original.path(), uri);
  ASSERT_TRUE(there.ok()) << there.status().ToString();
  EXPECT_EQ(there->instances, 4);
  EXPECT_EQ(there->markers, 1u);
  EXPECT_EQ(there->to, uri);  // no password in it to redact
  auto back_again = admin::MigrateStore(uri, back.path());
  ASSERT_TRUE(back_again.ok()) << back_again.status().ToString();
  EXPECT_EQ(back_again->instances, 4);
  EXPECT_EQ(there->taught_clouds, 1);
  EXPECT_EQ(back_again->taught_clouds, 1);
  auto returned = KnowledgeStore::Open(back.path()).value();
  EXPECT_EQ(returned->GetTaughtCloud(ids[0]).value(), std::string("taught\0cloud", 12));
  EXPECT_EQ(returned->GetTaughtCloud(ids[1]).value(), std::nullopt);
  returned.reset();

  auto first = KnowledgeStore::Open(original.path()).value()->Export();
  auto last = KnowledgeStore::Open(back.path()).value()->Export();
  ASSERT_TRUE(first.ok() && last.ok());
  ASSERT_EQ(last->instances.size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(last->instances[i].instance.id, ids[i]);
    EXPECT_EQ(InstanceChecksum(last->instances[i]), InstanceChecksum(first->instances[i]));
    EXPECT_EQ(last->instances[i].metadata.name, first->instances[i].metadata.name);
  }
  EXPECT_EQ(last->state.taught, 5);
  EXPECT_EQ(last->markers.at("seed"), "done");
  EXPECT_EQ(last->last_assigned_id, first->last_assigned_id);

  // Either target already holds a base: refused, and the target keeps what it had.
  auto again = admin::MigrateStore(original.path(), uri);
  EXPECT_EQ(again.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(again.status().message().find("is not empty"), std::string::npos);
  EXPECT_EQ(KnowledgeStore::Open(uri).value()->Count().value(), 4);
}

TEST(Migrate, AMissingSourceIsNotFoundAndCreatesNothing) {
  TempDatabase missing, target;
  auto report = admin::MigrateStore(missing.path(), target.path());
  EXPECT_EQ(report.status().code(), core::StatusCode::kNotFound);
  EXPECT_NE(::access(missing.path().c_str(), F_OK), 0);
}

}  // namespace
}  // namespace affordance::storage
