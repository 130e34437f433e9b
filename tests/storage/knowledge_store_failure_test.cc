// Writes that fail return an error and leave every acknowledged write, and nothing of the
// failed one, in the file: read-only store, write lock held elsewhere, failure mid-transaction.
#include <gtest/gtest.h>

#include "storage/knowledge_store.h"
#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::MakeInstance;
using testing::RawDatabase;
using testing::StorePlan;
using testing::TempDatabase;

// Two instances with records {1,1} and {2,2}; returns their ids.
std::vector<core::InstanceId> Populate(KnowledgeStore& store) {
  std::vector<core::InstanceId> ids;
  for (int i = 1; i <= 2; ++i) {
    LearnerState state;
    state.taught = i;
    auto id = store.CommitTeach(StorePlan(i, i), MakeInstance(i, {"graspable"}), {}, state);
    EXPECT_TRUE(id.ok()) << id.status().ToString();
    ids.push_back(id.ok() ? *id : 0);
  }
  return ids;
}

void ExpectUnchanged(KnowledgeStore& store, const std::vector<core::InstanceId>& ids) {
  auto all = store.LoadAll();
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  ASSERT_EQ(all->size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ((*all)[i].instance.id, ids[i]);
    EXPECT_EQ((*all)[i].instance.record.attempts, static_cast<int>(i + 1));
  }
  EXPECT_EQ(store.LoadLearnerState()->taught, static_cast<int>(ids.size()));
  EXPECT_TRUE(store.IntegrityCheck().ok());
}

// A plan touching everything: a new instance, an update of ids[0], a drop of ids[1].
core::TeachPlan FullPlan(const std::vector<core::InstanceId>& ids) {
  core::TeachPlan plan = StorePlan();
  plan.record_updates = {{ids[0], {50, 40}}};
  plan.drops = {ids[1]};
  return plan;
}

TEST(KnowledgeStoreFailure, ReadOnlyStoreRefusesWritesAndKeepsData) {
  TempDatabase db;
  std::vector<core::InstanceId> ids;
  {
    auto store = KnowledgeStore::Open(db.path());
    ASSERT_TRUE(store.ok());
    ids = Populate(**store);
  }
  StoreOptions options;
  options.read_only = true;
  auto store = KnowledgeStore::Open(db.path(), options);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  ExpectUnchanged(**store, ids);
  LearnerState state;
  state.taught = 99;
  auto id = (*store)->CommitTeach(FullPlan(ids), MakeInstance(9, {"pushable"}), {}, state);
  EXPECT_EQ(id.status().code(), core::StatusCode::kFailedPrecondition) << id.status().ToString();
  EXPECT_EQ((*store)->Remove({ids[0]}).status().code(), core::StatusCode::kFailedPrecondition);
  store->reset();
  auto writable = KnowledgeStore::Open(db.path());
  ASSERT_TRUE(writable.ok());
  ExpectUnchanged(**writable, ids);
}

TEST(KnowledgeStoreFailure, WriteLockHeldElsewhereIsUnavailableAndHarmless) {
  TempDatabase db;
  StoreOptions options;
  options.busy_timeout_ms = 50;
  auto store = KnowledgeStore::Open(db.path(), options);
  ASSERT_TRUE(store.ok());
  const auto ids = Populate(**store);
  RawDatabase other(db.path());
  sqlite3_busy_timeout(other.get(), 0);
  other.Exec("BEGIN IMMEDIATE");
  auto id = (*store)->CommitTeach(FullPlan(ids), MakeInstance(9, {"pushable"}), {}, {});
  EXPECT_EQ(id.status().code(), core::StatusCode::kUnavailable) << id.status().ToString();
  EXPECT_EQ((*store)->Remove({ids[0]}).status().code(), core::StatusCode::kUnavailable);
  other.Exec("ROLLBACK");
  ExpectUnchanged(**store, ids);
  LearnerState state;
  state.taught = 3;
  EXPECT_TRUE(
      (*store)->CommitTeach(StorePlan(3, 3), MakeInstance(9, {"pushable"}), {}, state).ok());
}

TEST(KnowledgeStoreFailure, FailureAtTheLastStepRollsBackTheWholeTeach) {
  TempDatabase db;
  auto store = KnowledgeStore::Open(db.path());
  ASSERT_TRUE(store.ok());
  const auto ids = Populate(**store);
  // Saving the learner state is the last statement of CommitTeach: make it fail.
  RawDatabase other(db.path());
  other.Exec(
      "CREATE TRIGGER fail_state BEFORE INSERT ON learner_state "
      "BEGIN SELECT RAISE(ABORT, 'injected failure'); END");
  auto id = (*store)->CommitTeach(FullPlan(ids), MakeInstance(9, {"pushable"}), {}, {});
  ASSERT_FALSE(id.ok());
  EXPECT_NE(id.status().message().find("injected failure"), std::string::npos);
  ExpectUnchanged(**store, ids);  // no new instance, ids[0] not updated, ids[1] not dropped
  other.Exec("DROP TRIGGER fail_state");
  auto retried = (*store)->CommitTeach(FullPlan(ids), MakeInstance(9, {"pushable"}), {}, {});
  ASSERT_TRUE(retried.ok()) << retried.status().ToString();
  auto all = (*store)->LoadAll();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);  // ids[1] dropped, the new one added
  EXPECT_EQ((*all)[0].instance.record.attempts, 50);
  EXPECT_EQ((*all)[1].instance.id, *retried);
}

}  // namespace
}  // namespace affordance::storage
