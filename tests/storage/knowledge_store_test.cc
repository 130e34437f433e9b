// KnowledgeStore on real SQLite files: commit, load, remove, metadata, IB3 records, learner
// state, reopening, listing and the schema checks at open.
#include "storage/knowledge_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::ExpectSameRepresentation;
using testing::MakeInstance;
using testing::RawDatabase;
using testing::StorePlan;
using testing::TempDatabase;

std::unique_ptr<KnowledgeStore> OpenOrDie(const std::string& path, StoreOptions options = {}) {
  auto store = KnowledgeStore::Open(path, options);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  return store.ok() ? std::move(store).value() : nullptr;
}

core::InstanceId CommitOrDie(KnowledgeStore& store, const core::Instance& instance,
                             const core::TeachPlan& plan = StorePlan(),
                             const InstanceMetadata& metadata = {},
                             const LearnerState& state = {}) {
  auto id = store.CommitTeach(plan, instance, metadata, state);
  EXPECT_TRUE(id.ok()) << id.status().ToString();
  return id.ok() ? *id : 0;
}

TEST(KnowledgeStore, CreatesTheCurrentSchemaVersion) {
  TempDatabase db;
  {
    auto store = OpenOrDie(db.path());
    ASSERT_NE(store, nullptr);
    EXPECT_EQ(KnowledgeStore::SchemaVersion(), 3);  // v2: metadata checksums, v3: content_sha256
    EXPECT_GT(store->SizeBytes(), 0);
    EXPECT_EQ(store->path(), db.path());
  }
  RawDatabase raw(db.path());
  EXPECT_EQ(raw.QueryInt("PRAGMA user_version"), KnowledgeStore::SchemaVersion());
  EXPECT_EQ(raw.QueryInt("SELECT count(*) FROM sqlite_schema WHERE type='table' AND name IN "
                         "('instances','instance_labels','representations','learner_state')"),
            4);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(raw.get(), "PRAGMA journal_mode", -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)), "wal");
  sqlite3_finalize(s);
}

TEST(KnowledgeStore, CommitLoadAndGetRoundTripEverything) {
  TempDatabase db;
  auto store = OpenOrDie(db.path());
  ASSERT_NE(store, nullptr);
  const core::Instance a = MakeInstance(1, {"rollable", "graspable"});  // unsorted on purpose
  const core::Instance b = MakeInstance(2, {"pushable"});
  InstanceMetadata metadata{"mug-03", "kinect:frame-118", "handle left", 1700000000123};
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

TEST(KnowledgeStore, PlanWithoutStoreInsertsNothingButSavesState) {
  TempDatabase db;
  auto store = OpenOrDie(db.path());
  ASSERT_NE(store, nullptr);
  core::TeachPlan plan;  // correct classification: IB2 stores nothing
  plan.correct = true;
  LearnerState state;
  state.taught = 5;
  EXPECT_EQ(CommitOrDie(*store, MakeInstance(1, {"graspable"}), plan, {}, state), 0);
  EXPECT_EQ(store->Count().value(), 0);
  EXPECT_EQ(store->LoadLearnerState()->taught, 5);
}

TEST(KnowledgeStore, RejectsAnInstanceWithoutLabels) {
  TempDatabase db;
  auto store = OpenOrDie(db.path());
  ASSERT_NE(store, nullptr);
  auto id = store->CommitTeach(StorePlan(), MakeInstance(1, {}), {}, {});
  EXPECT_EQ(id.status().code(), core::StatusCode::kInvalidArgument);
  id = store->CommitTeach(StorePlan(), MakeInstance(1, {"a", ""}), {}, {});
  EXPECT_EQ(id.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(store->Count().value(), 0);
}

TEST(KnowledgeStore, AppliesRecordUpdatesAndDropsWithTheNewInstance) {
  TempDatabase db;
  auto store = OpenOrDie(db.path());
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
  RawDatabase raw(db.path());
  EXPECT_EQ(
      raw.QueryInt("SELECT count(*) FROM instance_labels WHERE instance_id=" + std::to_string(id2)),
      0);
  EXPECT_EQ(
      raw.QueryInt("SELECT count(*) FROM representations WHERE instance_id=" + std::to_string(id2)),
      0);
}

TEST(KnowledgeStore, RemoveCountsExistingIdsAndNeverReusesThem) {
  TempDatabase db;
  auto store = OpenOrDie(db.path());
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

TEST(KnowledgeStore, LearnerStateRoundTripsAndDefaultsToEmpty) {
  TempDatabase db;
  auto store = OpenOrDie(db.path());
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

TEST(KnowledgeStore, ReopenedStoreHasEverything) {
  TempDatabase db;
  const core::Instance a = MakeInstance(5, {"liftable"});
  core::InstanceId id = 0;
  {
    auto store = OpenOrDie(db.path());
    ASSERT_NE(store, nullptr);
    LearnerState state;
    state.class_counts[{"liftable"}] = 1;
    state.taught = 1;
    id = CommitOrDie(*store, a, StorePlan(2, 1), {"box", "", "", 0}, state);
  }
  StoreOptions options;
  options.create_if_missing = false;
  auto store = OpenOrDie(db.path(), options);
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

TEST(KnowledgeStore, ListsIdsByLabelWithPagingAndCountsLabels) {
  TempDatabase db;
  auto store = OpenOrDie(db.path());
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

TEST(KnowledgeStore, MissingFileWithoutCreateIsNotFound) {
  TempDatabase db;
  StoreOptions options;
  options.create_if_missing = false;
  auto store = KnowledgeStore::Open(db.path(), options);
  EXPECT_EQ(store.status().code(), core::StatusCode::kNotFound);
  EXPECT_EQ(KnowledgeStore::Open("", {}).status().code(), core::StatusCode::kInvalidArgument);
}

TEST(KnowledgeStore, RefusesASchemaNewerThanTheBinary) {
  TempDatabase db;
  { ASSERT_NE(OpenOrDie(db.path()), nullptr); }
  { RawDatabase(db.path()).Exec("PRAGMA user_version = 99"); }
  auto store = KnowledgeStore::Open(db.path());
  ASSERT_EQ(store.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("database schema v99 is newer than this binary (v" +
                                          std::to_string(KnowledgeStore::SchemaVersion()) + ")"),
            std::string::npos)
      << store.status().message();
  RawDatabase raw(db.path());  // refused without being modified
  EXPECT_EQ(raw.QueryInt("PRAGMA user_version"), 99);
}

TEST(KnowledgeStore, MetadataChecksumsAreStampedVerifiedAndBackfilled) {
  TempDatabase db;
  {
    auto store = OpenOrDie(db.path());
    InstanceMetadata metadata;
    metadata.name = "drawer front";
    metadata.note = "left of the sink";
    CommitOrDie(*store, MakeInstance(1, {"grab_pull", "rigid"}), StorePlan(), metadata);
    CommitOrDie(*store, MakeInstance(2, {"rigid"}));
  }
  {  // a row from before schema v2 has no checksum: the next read-write open computes it
    RawDatabase raw(db.path());
    raw.Exec("UPDATE instances SET metadata_crc32 = NULL WHERE id = 1");
  }
  { ASSERT_TRUE(OpenOrDie(db.path())->LoadAll().ok()); }
  EXPECT_EQ(RawDatabase(db.path()).QueryInt("SELECT count(*) FROM instances WHERE "
                                            "metadata_crc32 IS NULL"),
            0);
  // A changed label, name or note no longer matches its checksum.
  for (const char* tamper : {"UPDATE instance_labels SET label = 'grab_push' WHERE instance_id = 1 "
                             "AND label = 'grab_pull'",
                             "UPDATE instances SET note = 'right of the sink' WHERE id = 1"}) {
    TempDatabase copy;
    {
      auto store = OpenOrDie(copy.path());
      InstanceMetadata metadata;
      metadata.note = "left of the sink";
      CommitOrDie(*store, MakeInstance(1, {"grab_pull", "rigid"}), StorePlan(), metadata);
    }
    RawDatabase(copy.path()).Exec(tamper);
    auto loaded = OpenOrDie(copy.path())->LoadAll();
    EXPECT_EQ(loaded.status().code(), core::StatusCode::kDataLoss) << tamper;
    EXPECT_NE(loaded.status().message().find("instance 1: its labels or metadata fail"),
              std::string::npos)
        << loaded.status().message();
  }
}

TEST(KnowledgeStore, ExclusiveOpenLocksOutASecondOpenerUntilClosed) {
  TempDatabase db;
  StoreOptions exclusive;
  exclusive.exclusive = true;
  {
    auto first = OpenOrDie(db.path(), exclusive);
    auto second = KnowledgeStore::Open(db.path(), exclusive);
    ASSERT_EQ(second.status().code(), core::StatusCode::kFailedPrecondition);
    EXPECT_NE(second.status().message().find("in use by another process (pid " +
                                             std::to_string(getpid()) + ")"),
              std::string::npos)
        << second.status().message();
    StoreOptions reader;  // tools reading beside the daemon are not locked out
    reader.read_only = true;
    EXPECT_TRUE(KnowledgeStore::Open(db.path(), reader).ok());
  }
  EXPECT_TRUE(KnowledgeStore::Open(db.path(), exclusive).ok());  // released with the store
}

TEST(KnowledgeStore, AnEmptyFileIsNotTakenForANewStore) {
  TempDatabase db;
  { std::ofstream(db.path(), std::ios::binary | std::ios::trunc); }
  auto store = KnowledgeStore::Open(db.path());
  ASSERT_EQ(store.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("empty file (0 bytes)"), std::string::npos);
}

TEST(KnowledgeStore, MarkersAreKeptBesideTheLearnerState) {
  TempDatabase db;
  {
    auto store = OpenOrDie(db.path());
    EXPECT_EQ(*store->GetMarker("seed"), "");
    ASSERT_TRUE(store->SetMarker("seed", "pending").ok());
    EXPECT_EQ(store->SetMarker("", "x").code(), core::StatusCode::kInvalidArgument);
  }
  auto store = OpenOrDie(db.path());
  EXPECT_EQ(*store->GetMarker("seed"), "pending");
  EXPECT_TRUE(store->LoadLearnerState().ok());  // the marker is not learner state
  ASSERT_TRUE(store->SetMarker("seed", "").ok());
  EXPECT_EQ(*store->GetMarker("seed"), "");
// A v1 knowledge base (no content hash column) is migrated in place: its instances are kept,
// with an empty hash, and new ones record theirs.
TEST(KnowledgeStore, MigratesAVersionOneDatabaseKeepingItsInstances) {
  TempDatabase db;
  core::InstanceId old_id = 0;
  {
    auto store = OpenOrDie(db.path());
    ASSERT_NE(store, nullptr);
    old_id = CommitOrDie(*store, MakeInstance(1, {"box"}));
  }
  {
    RawDatabase raw(db.path());  // back to v1, as a v1 binary left it
    raw.Exec("DROP INDEX instances_by_content");
    raw.Exec("ALTER TABLE instances DROP COLUMN content_sha256");
    raw.Exec("PRAGMA user_version = 1");
  }
  auto store = OpenOrDie(db.path());
  ASSERT_NE(store, nullptr);
  InstanceMetadata metadata;
  metadata.content_sha256 = std::string(64, 'a');
  const core::InstanceId new_id =
      CommitOrDie(*store, MakeInstance(2, {"cup"}), StorePlan(), metadata);
  auto all = store->LoadAll();
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].instance.id, old_id);
  EXPECT_EQ((*all)[0].metadata.content_sha256, "");
  EXPECT_EQ((*all)[1].instance.id, new_id);
  EXPECT_EQ((*all)[1].metadata.content_sha256, std::string(64, 'a'));
  EXPECT_EQ(RawDatabase(db.path()).QueryInt("PRAGMA user_version"), 2);
}

TEST(KnowledgeStore, RefusesAnotherApplicationsDatabase) {
  TempDatabase db;
  { RawDatabase(db.path()).Exec("CREATE TABLE photos(id INTEGER PRIMARY KEY)"); }
  auto store = KnowledgeStore::Open(db.path());
  EXPECT_EQ(store.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("not an affordance knowledge base"), std::string::npos);
}

TEST(KnowledgeStore, AFileThatIsNotADatabaseIsDataLoss) {
  TempDatabase db;
  {
    std::ofstream out(db.path(), std::ios::binary);
    out << std::string(8192, 'x');
  }
  auto store = KnowledgeStore::Open(db.path());
  EXPECT_EQ(store.status().code(), core::StatusCode::kDataLoss) << store.status().ToString();
}

}  // namespace
}  // namespace affordance::storage
