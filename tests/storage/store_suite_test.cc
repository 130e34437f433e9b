// The shared storage suite: every test runs against each backend behind KnowledgeStore, an
// SQLite file and a database on a real PostgreSQL 15 server (tests/storage/postgres_server.h):
// commit, load, remove, metadata, IB3 records, learner state, markers, reopening, listing,
// checksums, the schema version, the change feed, concurrent writers, export and import.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "storage/knowledge_store.h"
#include "storage/stored_instance.h"
#include "tests/storage/store_backend.h"

namespace affordance::storage {
namespace {

using testing::CommitOrDie;
using testing::ExpectSameRepresentation;
using testing::MakeInstance;
using testing::StorePlan;

class StoreSuite : public testing::StoreBackend {};

TEST_P(StoreSuite, CreatesTheCurrentSchemaVersionUnderOneNumber) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  // v2 checksums, v3 content_sha256, v4 changes, v5 taught clouds
  EXPECT_EQ(KnowledgeStore::SchemaVersion(), 5);
  EXPECT_EQ(
      QueryRaw(postgres() ? "SELECT max(version) FROM schema_versions" : "PRAGMA user_version"),
      KnowledgeStore::SchemaVersion());
  EXPECT_EQ(QueryRaw("SELECT count(*) FROM instances"), 0);
  EXPECT_EQ(store->path(), store->locator());
  EXPECT_GT(store->SizeBytes(), 0);
}

TEST_P(StoreSuite, CommitLoadAndGetRoundTripEverything) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  const core::Instance a = MakeInstance(1, {"rollable", "graspable"});  // unsorted on purpose
  const core::Instance b = MakeInstance(2, {"pushable"});
  InstanceMetadata metadata{"mug-03", "kinect:frame-118", "handle left", 1700000000123, ""};
  const core::InstanceId id_a = CommitOrDie(*store, a, StorePlan(4, 3), metadata);
  const core::InstanceId id_b = CommitOrDie(*store, b);
  EXPECT_GT(id_a, 0);
  EXPECT_GT(id_b, id_a);

  auto all = store->LoadAll();
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  ASSERT_EQ(all->size(), 2u);
  const StoredInstance& first = (*all)[0];
  EXPECT_EQ(first.instance.id, id_a);
  EXPECT_EQ(first.instance.labels, (std::vector<std::string>{"graspable", "rollable"}));
  EXPECT_EQ(first.instance.record.attempts, 4);
  EXPECT_EQ(first.instance.record.successes, 3);
  EXPECT_EQ(first.metadata.name, "mug-03");
  EXPECT_EQ(first.metadata.source, "kinect:frame-118");
  EXPECT_EQ(first.metadata.note, "handle left");
  EXPECT_EQ(first.metadata.created_unix_ms, 1700000000123);
  EXPECT_EQ(first.stored_cloud_points, a.representation.cloud.size());
  ExpectSameRepresentation(a.representation, first.instance.representation);
  EXPECT_GT((*all)[1].metadata.created_unix_ms, 1600000000000);  // set by the store
  ExpectSameRepresentation(b.representation, (*all)[1].instance.representation);

  auto got = store->Get(id_b);
  ASSERT_TRUE(got.ok() && got->has_value());
  EXPECT_EQ((*got)->instance.labels, b.labels);
  ExpectSameRepresentation(b.representation, (*got)->instance.representation);
  auto missing = store->Get(id_b + 100);
  ASSERT_TRUE(missing.ok());
  EXPECT_FALSE(missing->has_value());
}

TEST_P(StoreSuite, PlanWithoutStoreInsertsNothingButSavesState) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  core::TeachPlan plan;  // correct classification: IB2 stores nothing
  plan.correct = true;
  LearnerState state;
  state.taught = 5;
  EXPECT_EQ(CommitOrDie(*store, MakeInstance(1, {"graspable"}), plan, {}, state), 0);
  EXPECT_EQ(store->Count().value(), 0);
  EXPECT_EQ(store->LoadLearnerState()->taught, 5);
}

TEST_P(StoreSuite, RejectsAnInstanceWithoutLabels) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  auto id = store->CommitTeach(StorePlan(), MakeInstance(1, {}), {}, {});
  EXPECT_EQ(id.status().code(), core::StatusCode::kInvalidArgument);
  id = store->CommitTeach(StorePlan(), MakeInstance(1, {"a", ""}), {}, {});
  EXPECT_EQ(id.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(store->Count().value(), 0);
}

TEST_P(StoreSuite, AppliesRecordUpdatesAndDropsWithTheNewInstance) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  const auto id1 = CommitOrDie(*store, MakeInstance(1, {"graspable"}));
  const auto id2 = CommitOrDie(*store, MakeInstance(2, {"graspable"}));
  const auto id3 = CommitOrDie(*store, MakeInstance(3, {"pushable"}));

  core::TeachPlan plan = StorePlan(1, 1);
  plan.record_updates = {{id1, {7, 2}}, {id3, {5, 5}}, {9999, {1, 1}}};  // 9999 is skipped
  plan.drops = {id2, 8888};
  const auto id4 = CommitOrDie(*store, MakeInstance(4, {"pushable"}), plan);

  auto all = store->LoadAll();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 3u);
  EXPECT_EQ((*all)[0].instance.id, id1);
  EXPECT_EQ((*all)[0].instance.record.attempts, 7);
  EXPECT_EQ((*all)[0].instance.record.successes, 2);
  EXPECT_EQ((*all)[1].instance.id, id3);
  EXPECT_EQ((*all)[1].instance.record.attempts, 5);
  EXPECT_EQ((*all)[2].instance.id, id4);
  EXPECT_EQ((*all)[2].instance.record.attempts, 1);
  // The drop cascaded to its labels and blobs.
  EXPECT_EQ(
      QueryRaw("SELECT count(*) FROM instance_labels WHERE instance_id=" + std::to_string(id2)), 0);
  EXPECT_EQ(
      QueryRaw("SELECT count(*) FROM representations WHERE instance_id=" + std::to_string(id2)), 0);
}

TEST_P(StoreSuite, RemoveCountsExistingIdsAndNeverReusesThem) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  const auto id1 = CommitOrDie(*store, MakeInstance(1, {"a"}));
  const auto id2 = CommitOrDie(*store, MakeInstance(2, {"b"}));
  const auto id3 = CommitOrDie(*store, MakeInstance(3, {"c"}));
  auto removed = store->Remove({id3, id1, id3, 12345});
  ASSERT_TRUE(removed.ok());
  EXPECT_EQ(*removed, 2);
  auto all = store->LoadAll();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 1u);
  EXPECT_EQ((*all)[0].instance.id, id2);
  EXPECT_GT(CommitOrDie(*store, MakeInstance(4, {"d"})), id3);  // the highest id is not reused
  EXPECT_EQ(store->Remove({}).value(), 0);
}

TEST_P(StoreSuite, LearnerStateRoundTripsAndDefaultsToEmpty) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  auto empty = store->LoadLearnerState();
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->class_counts.empty());
  EXPECT_EQ(empty->taught, 0);
  LearnerState state;
  state.class_counts[{"graspable"}] = 2;
  state.class_counts[{"graspable", "rollable"}] = 1;
  state.taught = 3;
  CommitOrDie(*store, MakeInstance(1, {"graspable"}), StorePlan(), {}, state);
  state.taught = 4;  // the next commit replaces it
  CommitOrDie(*store, MakeInstance(2, {"graspable"}), StorePlan(), {}, state);
  auto loaded = store->LoadLearnerState();
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->class_counts, state.class_counts);
  EXPECT_EQ(loaded->taught, 4);
}

TEST_P(StoreSuite, ReopenedStoreHasEverything) {
  const core::Instance a = MakeInstance(5, {"liftable"});
  core::InstanceId id = 0;
  {
    auto store = Open();
    ASSERT_NE(store, nullptr);
    LearnerState state;
    state.class_counts[{"liftable"}] = 1;
    state.taught = 1;
    id = CommitOrDie(*store, a, StorePlan(2, 1), {"box", "", "", 0, ""}, state);
  }
  StoreOptions options;
  options.create_if_missing = false;
  auto store = Open(options);
  ASSERT_NE(store, nullptr);
  auto all = store->LoadAll();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 1u);
  EXPECT_EQ((*all)[0].instance.id, id);
  EXPECT_EQ((*all)[0].metadata.name, "box");
  EXPECT_EQ((*all)[0].instance.record.successes, 1);
  ExpectSameRepresentation(a.representation, (*all)[0].instance.representation);
  EXPECT_EQ(store->LoadLearnerState()->taught, 1);
  EXPECT_TRUE(store->IntegrityCheck().ok());
}

TEST_P(StoreSuite, ListsIdsByLabelWithPagingAndCountsLabels) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  std::vector<core::InstanceId> graspable;
  for (unsigned i = 0; i < 7; ++i) {
    const bool g = i % 2 == 0;
    const auto id =
        CommitOrDie(*store, MakeInstance(i,
                                         g ? std::vector<std::string>{"graspable"}
                                           : std::vector<std::string>{"pushable", "rollable"},
                                         20));
    if (g) graspable.push_back(id);
  }
  std::vector<core::InstanceId> paged;
  ListQuery query{"graspable", 0, 3};
  for (;;) {
    auto page = store->ListIds(query);
    ASSERT_TRUE(page.ok());
    if (page->empty()) break;
    EXPECT_LE(page->size(), 3u);
    paged.insert(paged.end(), page->begin(), page->end());
    query.after_id = page->back();
  }
  EXPECT_EQ(paged, graspable);
  EXPECT_EQ(store->ListIds({"", 0, 0})->size(), 7u);
  EXPECT_TRUE(store->ListIds({"unknown", 0, 10})->empty());
  EXPECT_EQ(store->Count().value(), 7);
  const std::map<std::string, int> expected{{"graspable", 4}, {"pushable", 3}, {"rollable", 3}};
  EXPECT_EQ(store->CountByLabel().value(), expected);
}

TEST_P(StoreSuite, MarkersAreKeptBesideTheLearnerState) {
  {
    auto store = Open();
    EXPECT_EQ(*store->GetMarker("seed"), "");
    ASSERT_TRUE(store->SetMarker("seed", "pending").ok());
    EXPECT_EQ(store->SetMarker("", "x").code(), core::StatusCode::kInvalidArgument);
  }
  auto store = Open();
  EXPECT_EQ(*store->GetMarker("seed"), "pending");
  EXPECT_TRUE(store->LoadLearnerState().ok());  // the marker is not learner state
  ASSERT_TRUE(store->SetMarker("seed", "").ok());
  EXPECT_EQ(*store->GetMarker("seed"), "");
}

TEST_P(StoreSuite, ATamperedLabelOrNoteFailsTheMetadataChecksum) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  InstanceMetadata metadata;
  metadata.note = "left of the sink";
  const auto id =
      CommitOrDie(*store, MakeInstance(1, {"grab_pull", "rigid"}), StorePlan(), metadata);
  auto expect_loss = [&](const char* tamper) {
    auto loaded = store->LoadAll();
    EXPECT_EQ(loaded.status().code(), core::StatusCode::kDataLoss) << tamper;
    EXPECT_NE(loaded.status().message().find("instance " + std::to_string(id) +
                                             ": its labels or metadata fail"),
              std::string::npos)
        << loaded.status().message();
  };
  ExecRaw("UPDATE instance_labels SET label = 'grab_push' WHERE label = 'grab_pull'");
  expect_loss("label");
  ExecRaw("UPDATE instance_labels SET label = 'grab_pull' WHERE label = 'grab_push'");
  ASSERT_TRUE(store->LoadAll().ok());
  ExecRaw("UPDATE instances SET note = 'right of the sink'");
  expect_loss("note");
}

TEST_P(StoreSuite, AFlippedBlobFailsItsCrcNamingTheInstance) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  const auto id = CommitOrDie(*store, MakeInstance(1, {"graspable"}));
  ExecRaw("UPDATE representations SET crc32 = crc32 + 1 WHERE kind = 'descriptor'");
  auto loaded = store->LoadAll();
  ASSERT_EQ(loaded.status().code(), core::StatusCode::kDataLoss);
  EXPECT_NE(loaded.status().message().find("instance " + std::to_string(id) +
                                           ": 'descriptor' blob fails its CRC32 check"),
            std::string::npos)
      << loaded.status().message();
  ExecRaw("DELETE FROM representations WHERE kind = 'descriptor'");
  EXPECT_EQ(store->IntegrityCheck().code(), core::StatusCode::kDataLoss);
}

// A store opened read-only (inspection tools beside a daemon) refuses every write with
// FailedPrecondition and changes nothing.
// The taught cloud is kept byte for byte beside its instance, checked against its CRC, replaced
// by a second put, and removed with the instance.
TEST_P(StoreSuite, ATaughtCloudIsKeptBesideItsInstanceAndGoesWithIt) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  const core::InstanceId id = CommitOrDie(*store, MakeInstance(1, {"graspable"}));
  const core::InstanceId other = CommitOrDie(*store, MakeInstance(2, {"pushable"}));
  constexpr char kRaw[] = "PCD\0binary\xff\x00 payload";  // NULs and high bytes survive
  const std::string bytes(kRaw, sizeof kRaw - 1);
  ASSERT_TRUE(store->PutTaughtCloud(id, bytes).ok());
  EXPECT_EQ(store->GetTaughtCloud(id).value(), bytes);
  EXPECT_EQ(store->GetTaughtCloud(other).value(), std::nullopt);
  ASSERT_TRUE(store->PutTaughtCloud(id, "second").ok());
  EXPECT_EQ(store->GetTaughtCloud(id).value(), "second");
  EXPECT_EQ(store->PutTaughtCloud(987654, bytes).code(), core::StatusCode::kNotFound);
  EXPECT_EQ(QueryRaw("SELECT count(*) FROM taught_clouds"), 1);
  EXPECT_EQ(store->ChangesSince(0).value().latest_seq, 2);  // puts are not changes
  EXPECT_EQ(store->LoadAll().value().size(), 2u);

  ExecRaw("UPDATE taught_clouds SET crc32 = crc32 + 1");
  const auto damaged = store->GetTaughtCloud(id);
  EXPECT_EQ(damaged.status().code(), core::StatusCode::kDataLoss);
  EXPECT_NE(
      damaged.status().message().find("instance " + std::to_string(id) + ": the taught cloud"),
      std::string::npos)
      << damaged.status().message();

  ASSERT_EQ(store->Remove({id}).value(), 1);
  EXPECT_EQ(QueryRaw("SELECT count(*) FROM taught_clouds"), 0);
  EXPECT_EQ(store->GetTaughtCloud(id).value(), std::nullopt);
}

TEST_P(StoreSuite, AReadOnlyStoreRefusesEveryWriteAndKeepsTheData) {
  core::InstanceId id = 0;
  {
    auto store = Open();
    ASSERT_NE(store, nullptr);
    id = CommitOrDie(*store, MakeInstance(1, {"graspable"}));
    ASSERT_TRUE(store->SetMarker("seed", "done").ok());
  }
  StoreOptions options;
  options.read_only = true;
  options.create_if_missing = false;
  auto store = Open(options);
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->CommitTeach(StorePlan(), MakeInstance(2, {"a"}), {}, {}).status().code(),
            core::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store->Remove({id}).status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store->SetMarker("seed", "").code(), core::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store->PutTaughtCloud(id, "cloud").code(), core::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store->Count().value(), 1);
  EXPECT_EQ(store->GetMarker("seed").value(), "done");
  EXPECT_EQ(store->ChangesSince(0).value().latest_seq, 2);
}

// Every commit takes the next change sequence; ChangesSince answers exactly what happened after
// a sequence: instances added and still stored, ids removed, IB3 records updated.
TEST_P(StoreSuite, ChangesSinceAnswersAddsRemovalsAndRecordUpdates) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  auto empty = store->ChangesSince(0);
  ASSERT_TRUE(empty.ok()) << empty.status().ToString();
  EXPECT_EQ(empty->latest_seq, 0);
  const auto id1 = CommitOrDie(*store, MakeInstance(1, {"graspable"}));
  const auto id2 = CommitOrDie(*store, MakeInstance(2, {"pushable"}));
  auto first = store->ChangesSince(0);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_EQ(first->latest_seq, 2);
  ASSERT_EQ(first->added.size(), 2u);
  EXPECT_EQ(first->added[0].instance.id, id1);
  EXPECT_EQ(first->added[1].instance.id, id2);
  ExpectSameRepresentation(MakeInstance(2, {}).representation,
                           first->added[1].instance.representation);
  EXPECT_TRUE(first->removed.empty());

  core::TeachPlan plan = StorePlan(1, 0);  // adds id3, updates id1, drops id2
  plan.record_updates = {{id1, {9, 8}}};
  plan.drops = {id2};
  const auto id3 = CommitOrDie(*store, MakeInstance(3, {"rollable"}), plan);
  ASSERT_TRUE(store->SetMarker("seed", "done").ok());
  auto next = store->ChangesSince(first->latest_seq);
  ASSERT_TRUE(next.ok()) << next.status().ToString();
  EXPECT_EQ(next->latest_seq, 4);  // the teach and the marker
  ASSERT_EQ(next->added.size(), 1u);
  EXPECT_EQ(next->added[0].instance.id, id3);
  EXPECT_EQ(next->added[0].instance.labels, std::vector<std::string>{"rollable"});
  EXPECT_EQ(next->removed, std::vector<core::InstanceId>{id2});
  ASSERT_EQ(next->record_updates.size(), 1u);
  EXPECT_EQ(next->record_updates[0].first, id1);
  EXPECT_EQ(next->record_updates[0].second.attempts, 9);
  EXPECT_EQ(next->record_updates[0].second.successes, 8);

  EXPECT_EQ(store->Remove({id3, 777}).value(), 1);
  auto last = store->ChangesSince(next->latest_seq);
  ASSERT_TRUE(last.ok());
  EXPECT_TRUE(last->added.empty());  // id3 is gone
  EXPECT_EQ(last->removed, std::vector<core::InstanceId>{id3});
  auto nothing = store->ChangesSince(last->latest_seq);
  ASSERT_TRUE(nothing.ok());
  EXPECT_EQ(nothing->latest_seq, last->latest_seq);
  EXPECT_TRUE(nothing->added.empty() && nothing->removed.empty());
}

// A second store on the same base (another daemon) waits for a change and sees it; the bound
// of the wait is 1 s, the fleet's target for a teach to reach every daemon.
TEST_P(StoreSuite, WaitForChangeWakesWhenAnotherStoreCommits) {
  auto writer = Open();
  auto reader = Open();
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);
  auto quiet = reader->WaitForChange(0, 50);
  ASSERT_TRUE(quiet.ok()) << quiet.status().ToString();
  EXPECT_FALSE(*quiet);  // nothing committed yet: the wait times out

  std::atomic<bool> waiting{false};
  core::InstanceId id = 0;
  std::thread commit([&] {
    while (!waiting) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    id = CommitOrDie(*writer, MakeInstance(7, {"graspable"}));
  });
  waiting = true;
  auto woke = reader->WaitForChange(0, 1000);
  commit.join();
  ASSERT_TRUE(woke.ok()) << woke.status().ToString();
  EXPECT_TRUE(*woke);
  auto batch = reader->ChangesSince(0);
  ASSERT_TRUE(batch.ok());
  ASSERT_EQ(batch->added.size(), 1u);
  EXPECT_EQ(batch->added[0].instance.id, id);
  EXPECT_TRUE(reader->WaitForChange(0, 0).value());  // already newer: no wait
}

// Two stores commit from two threads at once: every acknowledged instance is stored once, ids
// are distinct, and the change feed lists every one of them.
TEST_P(StoreSuite, ConcurrentCommitsFromTwoStoresLoseNothing) {
  auto a = Open();
  auto b = Open();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  constexpr int kPerStore = 15;
  std::vector<core::InstanceId> ids_a, ids_b;
  auto teach = [](KnowledgeStore* store, unsigned seed, std::vector<core::InstanceId>* ids) {
    for (int i = 0; i < kPerStore; ++i) {
      auto id = store->CommitTeach(StorePlan(), MakeInstance(seed + i, {"graspable"}, 40), {}, {});
      ASSERT_TRUE(id.ok()) << id.status().ToString();
      ids->push_back(*id);
    }
  };
  std::thread first(teach, a.get(), 100u, &ids_a);
  std::thread second(teach, b.get(), 200u, &ids_b);
  first.join();
  second.join();
  std::set<core::InstanceId> acknowledged(ids_a.begin(), ids_a.end());
  acknowledged.insert(ids_b.begin(), ids_b.end());
  EXPECT_EQ(acknowledged.size(), 2u * kPerStore);
  auto all = a->LoadAll();
  ASSERT_TRUE(all.ok());
  std::set<core::InstanceId> stored;
  for (const auto& s : *all) stored.insert(s.instance.id);
  EXPECT_EQ(stored, acknowledged);
  auto feed = b->ChangesSince(0);
  ASSERT_TRUE(feed.ok());
  EXPECT_EQ(feed->latest_seq, 2 * kPerStore);
  EXPECT_EQ(feed->added.size(), 2u * kPerStore);
}

// Backup writes a new SQLite file holding the whole base (a snapshot), never over an existing
// file, on either backend.
TEST_P(StoreSuite, BackupWritesACompleteSqliteCopyAndNeverOverwrites) {
  auto store = Open();
  ASSERT_NE(store, nullptr);
  LearnerState state;
  state.taught = 2;
  CommitOrDie(*store, MakeInstance(1, {"graspable"}), StorePlan(2, 1));
  CommitOrDie(*store, MakeInstance(2, {"pushable"}), StorePlan(), {}, state);
  ASSERT_TRUE(store->SetMarker("seed", "done").ok());
  testing::TempDatabase copy;
  ASSERT_TRUE(store->Backup(copy.path()).ok());
  auto source = store->Export();
  auto copied = KnowledgeStore::Open(copy.path()).value()->Export();
  ASSERT_TRUE(source.ok() && copied.ok());
  ASSERT_EQ(copied->instances.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(copied->instances[i].instance.id, source->instances[i].instance.id);
    EXPECT_EQ(InstanceChecksum(copied->instances[i]), InstanceChecksum(source->instances[i]));
  }
  EXPECT_EQ(copied->state.taught, 2);
  EXPECT_EQ(copied->markers, source->markers);
  EXPECT_EQ(store->Backup(copy.path()).code(), core::StatusCode::kFailedPrecondition);
  EXPECT_EQ(store->Backup("").code(), core::StatusCode::kInvalidArgument);
}

// A follower that only ever asks ChangesSince(its last latest_seq) while two stores commit
// concurrently ends up with every instance: no commit becomes visible with a sequence below one
// already seen (sequences are taken in commit order), so an incremental fetch misses nothing.
TEST_P(StoreSuite, AnIncrementalFollowerMissesNoConcurrentCommit) {
  auto a = Open();
  auto b = Open();
  auto follower = Open();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  ASSERT_NE(follower, nullptr);
  constexpr int kPerStore = 12;
  std::atomic<int> writers{2};
  auto teach = [&writers](KnowledgeStore* store, unsigned seed) {
    for (int i = 0; i < kPerStore; ++i) {
      EXPECT_TRUE(store->CommitTeach(StorePlan(), MakeInstance(seed + i, {"a"}, 20), {}, {}).ok());
    }
    --writers;
  };
  std::thread first(teach, a.get(), 10u);
  std::thread second(teach, b.get(), 50u);
  std::set<core::InstanceId> followed;
  std::int64_t seq = 0;
  for (bool last = false; !last;) {
    last = writers == 0;  // one more fetch after both writers are done
    ASSERT_TRUE(follower->WaitForChange(seq, 20).ok());
    auto batch = follower->ChangesSince(seq);
    ASSERT_TRUE(batch.ok()) << batch.status().ToString();
    EXPECT_GE(batch->latest_seq, seq);
    for (const auto& s : batch->added) followed.insert(s.instance.id);
    seq = batch->latest_seq;
  }
  first.join();
  second.join();
  auto all = a->ListIds({"", 0, 0});
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(followed, std::set<core::InstanceId>(all->begin(), all->end()));
  EXPECT_EQ(followed.size(), 2u * kPerStore);
}

TEST_P(StoreSuite, ExportAndImportCopyEverythingAndKeepIds) {
  auto source = Open();
  ASSERT_NE(source, nullptr);
  LearnerState state;
  state.class_counts[{"graspable"}] = 2;
  state.taught = 3;
  InstanceMetadata metadata{"mug", "kinect:1", "", 1700000000000, std::string(64, 'c')};
  const auto id1 = CommitOrDie(*source, MakeInstance(1, {"graspable"}), StorePlan(3, 2), metadata);
  const auto id2 = CommitOrDie(*source, MakeInstance(2, {"graspable", "rollable"}));
  const auto id3 = CommitOrDie(*source, MakeInstance(3, {"pushable"}), StorePlan(), {}, state);
  ASSERT_EQ(source->Remove({id3}).value(), 1);  // the highest id is gone but stays used
  ASSERT_TRUE(source->SetMarker("calibration", std::string("\0\1\2", 3)).ok());
  auto snapshot = source->Export();
  ASSERT_TRUE(snapshot.ok()) << snapshot.status().ToString();
  EXPECT_EQ(snapshot->last_assigned_id, id3);
  ASSERT_EQ(snapshot->instances.size(), 2u);

  testing::TempDatabase copy;
  auto target = KnowledgeStore::Open(copy.path());
  ASSERT_TRUE(target.ok());
  ASSERT_TRUE((*target)->Import(*snapshot).ok());
  auto copied = (*target)->Export();
  ASSERT_TRUE(copied.ok()) << copied.status().ToString();
  ASSERT_EQ(copied->instances.size(), 2u);
  EXPECT_EQ(copied->instances[0].instance.id, id1);
  EXPECT_EQ(copied->instances[1].instance.id, id2);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(InstanceChecksum(copied->instances[i]), InstanceChecksum(snapshot->instances[i]));
  }
  EXPECT_EQ(copied->instances[0].metadata.content_sha256, std::string(64, 'c'));
  EXPECT_EQ(copied->state.class_counts, state.class_counts);
  EXPECT_EQ(copied->markers, snapshot->markers);
  EXPECT_GT(CommitOrDie(**target, MakeInstance(4, {"a"})), id3);  // never reuses a used id
  EXPECT_EQ((*target)->Import(*snapshot).code(), core::StatusCode::kFailedPrecondition);

  // And back into this backend: an empty store takes it, a non-empty one refuses.
  EXPECT_EQ(source->Import(*snapshot).code(), core::StatusCode::kFailedPrecondition);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreSuite, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace affordance::storage
