// The change feed's bounded window, on each backend (the shared suite's fixture): PruneChanges
// keeps the rows of the last StoreOptions::change_window sequences, ChangesSince within the
// window answers as before, and a sequence behind it is told to reload.
#include <gtest/gtest.h>

#include "storage/knowledge_store.h"
#include "tests/storage/store_backend.h"

namespace affordance::storage {
namespace {

using testing::CommitOrDie;
using testing::MakeInstance;

class ChangeWindow : public testing::StoreBackend {};

TEST_P(ChangeWindow, PruningKeepsTheWindowAndSendsOlderFollowersToReload) {
  StoreOptions options;
  options.change_window = 3;
  auto store = Open(options);
  ASSERT_NE(store, nullptr);
  std::vector<core::InstanceId> ids;
  for (unsigned seed = 1; seed <= 6; ++seed) {  // sequences 1..6, one 'add' row each
    ids.push_back(CommitOrDie(*store, MakeInstance(seed, {"graspable"}, 20)));
  }
  ASSERT_TRUE(store->Remove({ids[4]}).ok());  // sequence 7: a 'remove' row
  EXPECT_EQ(QueryRaw("SELECT count(*) FROM changes"), 7);

  auto pruned = store->PruneChanges();
  ASSERT_TRUE(pruned.ok()) << pruned.status().ToString();
  EXPECT_EQ(*pruned, 4);  // sequences 1..4
  EXPECT_EQ(QueryRaw("SELECT count(*) FROM changes"), 3);
  EXPECT_EQ(QueryRaw("SELECT min(seq) FROM changes"), 5);
  auto again = store->PruneChanges();
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, 0);  // nothing left beyond the window

  // Within the window: the incremental answer, as before pruning.
  auto recent = store->ChangesSince(4);
  ASSERT_TRUE(recent.ok()) << recent.status().ToString();
  EXPECT_FALSE(recent->reload);
  EXPECT_EQ(recent->latest_seq, 7);
  ASSERT_EQ(recent->added.size(), 1u);  // 5 was removed since, 6 is still stored
  EXPECT_EQ(recent->added.front().instance.id, ids[5]);
  EXPECT_EQ(recent->removed, std::vector<core::InstanceId>{ids[4]});

  // Behind it (and from the start): reload, nothing partial.
  for (const std::int64_t behind : {std::int64_t{0}, std::int64_t{3}}) {
    auto old = store->ChangesSince(behind);
    ASSERT_TRUE(old.ok()) << old.status().ToString();
    EXPECT_TRUE(old->reload) << behind;
    EXPECT_EQ(old->latest_seq, 7);
    EXPECT_TRUE(old->added.empty() && old->removed.empty() && old->record_updates.empty());
  }
  // Up to date: nothing to do, whatever was pruned.
  auto current = store->ChangesSince(7);
  ASSERT_TRUE(current.ok());
  EXPECT_FALSE(current->reload);
  EXPECT_TRUE(current->added.empty());

  // The window follows new commits; a store with no window keeps every row.
  CommitOrDie(*store, MakeInstance(9, {"pushable"}, 20));
  StoreOptions keep_all;
  keep_all.change_window = 0;
  auto unbounded = Open(keep_all);
  ASSERT_NE(unbounded, nullptr);
  auto none = unbounded->PruneChanges();
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(*none, 0);
  auto more = store->PruneChanges();
  ASSERT_TRUE(more.ok());
  EXPECT_EQ(*more, 1);  // sequence 5
  auto behind = store->ChangesSince(4);
  ASSERT_TRUE(behind.ok());
  EXPECT_TRUE(behind->reload);
}

INSTANTIATE_TEST_SUITE_P(Backends, ChangeWindow, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace affordance::storage
