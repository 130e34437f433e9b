// What only the SQLite backend has: WAL, the schema checks and migrations by user_version, the
// exclusive lock, empty and foreign files. The backend-neutral tests (commit, load, remove,
// metadata, records, learner state, markers, listing) are the shared suite,
// tests/storage/store_suite_test.cc.
#include "storage/knowledge_store.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::CommitOrDie;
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

TEST(KnowledgeStore, CreatesTheCurrentSchemaVersion) {
  TempDatabase db;
  {
    auto store = OpenOrDie(db.path());
    ASSERT_NE(store, nullptr);
    // v2 checksums, v3 content_sha256, v4 changes, v5 taught clouds
    EXPECT_EQ(KnowledgeStore::SchemaVersion(), 5);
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

// A knowledge base from before content hashes and the change feed (schema v2) is migrated in
// place: its instances are kept, with an empty hash, and new ones record theirs.
TEST(KnowledgeStore, MigratesADatabaseFromBeforeContentHashesKeepingItsInstances) {
  TempDatabase db;
  core::InstanceId old_id = 0;
  {
    auto store = OpenOrDie(db.path());
    ASSERT_NE(store, nullptr);
    old_id = CommitOrDie(*store, MakeInstance(1, {"box"}));
  }
  {
    RawDatabase raw(db.path());  // back to v2, as a binary before content hashes left it
    raw.Exec("DROP TABLE taught_clouds");
    raw.Exec("DROP TABLE changes");
    raw.Exec("DROP TABLE change_head");
    raw.Exec("DROP INDEX instances_by_content");
    raw.Exec("ALTER TABLE instances DROP COLUMN content_sha256");
    raw.Exec("PRAGMA user_version = 2");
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
  EXPECT_EQ(RawDatabase(db.path()).QueryInt("PRAGMA user_version"),
            KnowledgeStore::SchemaVersion());
  // An instance from before taught clouds (v5) has none.
  EXPECT_EQ(store->GetTaughtCloud(old_id).value(), std::nullopt);
  // The change feed (v4) counts the instances it found as added by change 1.
  auto feed = store->ChangesSince(0);
  ASSERT_TRUE(feed.ok()) << feed.status().ToString();
  EXPECT_EQ(feed->latest_seq, 2);
  ASSERT_EQ(feed->added.size(), 2u);
  EXPECT_EQ(feed->added[0].instance.id, old_id);
  auto since_migration = store->ChangesSince(1);
  ASSERT_TRUE(since_migration.ok());
  ASSERT_EQ(since_migration->added.size(), 1u);
  EXPECT_EQ(since_migration->added[0].instance.id, new_id);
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
