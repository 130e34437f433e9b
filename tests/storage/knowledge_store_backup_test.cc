// Online backup (VACUUM INTO on its own connection) while another thread keeps teaching.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "storage/knowledge_store.h"
#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::ExpectSameRepresentation;
using testing::MakeInstance;
using testing::StorePlan;
using testing::TempDatabase;

void ExpectSameInstances(const std::vector<StoredInstance>& expected,
                         const std::vector<StoredInstance>& actual) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(actual[i].instance.id, expected[i].instance.id);
    EXPECT_EQ(actual[i].instance.labels, expected[i].instance.labels);
    EXPECT_EQ(actual[i].metadata.name, expected[i].metadata.name);
    ExpectSameRepresentation(expected[i].instance.representation,
                             actual[i].instance.representation);
  }
}

TEST(KnowledgeStoreBackup, ConsistentSnapshotWhileAnotherThreadWrites) {
  TempDatabase db, during, after;
  auto opened = KnowledgeStore::Open(db.path());
  ASSERT_TRUE(opened.ok());
  KnowledgeStore& store = **opened;
  for (unsigned i = 0; i < 10; ++i) {
    LearnerState state;
    state.taught = static_cast<int>(i + 1);
    ASSERT_TRUE(store.CommitTeach(StorePlan(), MakeInstance(i, {"graspable"}), {}, state).ok());
  }

  std::atomic<bool> stop{false};
  std::atomic<int> written{0};
  std::thread writer([&] {
    for (unsigned i = 10; !stop && i < 500; ++i) {
      LearnerState state;
      state.taught = static_cast<int>(i + 1);
      InstanceMetadata metadata{"obj-" + std::to_string(i), "", "", 0, ""};
      if (!store.CommitTeach(StorePlan(), MakeInstance(i, {"pushable"}), metadata, state).ok()) {
        return;
      }
      ++written;
    }
  });
  while (written < 5) std::this_thread::yield();
  core::Status backed_up = store.Backup(during.path());
  stop = true;
  writer.join();
  ASSERT_TRUE(backed_up.ok()) << backed_up.ToString();
  EXPECT_GE(written.load(), 5);

  // The snapshot opens, passes its checks, and is a consistent prefix of the live store: every
  // instance it has is identical to the live one and its learner state matches its count.
  auto snapshot = KnowledgeStore::Open(during.path());
  ASSERT_TRUE(snapshot.ok()) << snapshot.status().ToString();
  EXPECT_TRUE((*snapshot)->IntegrityCheck().ok());
  auto copied = (*snapshot)->LoadAll();
  auto live = store.LoadAll();
  ASSERT_TRUE(copied.ok() && live.ok());
  ASSERT_GE(copied->size(), 15u);
  ASSERT_LE(copied->size(), live->size());
  ExpectSameInstances(std::vector<StoredInstance>(live->begin(), live->begin() + copied->size()),
                      *copied);
  EXPECT_EQ((*snapshot)->LoadLearnerState()->taught, static_cast<int>(copied->size()));

  // Once writes stop, a backup has exactly the same instances.
  ASSERT_TRUE(store.Backup(after.path()).ok());
  auto quiet = KnowledgeStore::Open(after.path());
  ASSERT_TRUE(quiet.ok());
  auto quiet_all = (*quiet)->LoadAll();
  ASSERT_TRUE(quiet_all.ok());
  ExpectSameInstances(*live, *quiet_all);
}

TEST(KnowledgeStoreBackup, RefusesAnExistingDestination) {
  TempDatabase db, destination;
  auto store = KnowledgeStore::Open(db.path());
  ASSERT_TRUE(store.ok());
  {
    std::ofstream out(destination.path());
    out << "precious";
  }
  core::Status status = (*store)->Backup(destination.path());
  EXPECT_EQ(status.code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(status.message().find("already exists"), std::string::npos);
  std::ifstream in(destination.path());
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");  // untouched
  EXPECT_EQ((*store)->Backup("").code(), core::StatusCode::kInvalidArgument);
  EXPECT_FALSE((*store)->Backup("/nonexistent-dir/backup.db").ok());
}

}  // namespace
}  // namespace affordance::storage
