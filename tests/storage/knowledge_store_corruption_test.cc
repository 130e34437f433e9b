// Corrupt files and blobs: checksums name the instance, the decoder survives hostile blobs whose
// checksum was forged to match, and quick_check at open reports a damaged file as DataLoss.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>

#include "storage/crc32.h"
#include "storage/knowledge_store.h"
#include "storage/stored_instance.h"
#include "tests/storage/test_util.h"

namespace affordance::storage {
namespace {

using testing::MakeInstance;
using testing::RawDatabase;
using testing::StorePlan;
using testing::TempDatabase;

// Three instances; returns their ids.
std::vector<core::InstanceId> Populate(const std::string& path) {
  auto store = KnowledgeStore::Open(path);
  EXPECT_TRUE(store.ok());
  std::vector<core::InstanceId> ids;
  for (unsigned i = 0; i < 3; ++i) {
    auto id = (*store)->CommitTeach(StorePlan(), MakeInstance(i, {"graspable"}), {}, {});
    EXPECT_TRUE(id.ok());
    ids.push_back(id.ok() ? *id : 0);
  }
  return ids;
}

void ExpectDataLossNaming(const core::Status& status, core::InstanceId id) {
  EXPECT_EQ(status.code(), core::StatusCode::kDataLoss) << status.ToString();
  EXPECT_NE(status.message().find("instance " + std::to_string(id)), std::string::npos)
      << status.message();
}

TEST(KnowledgeStoreCorruption, FlippedByteInABlobIsDataLossNamingTheInstance) {
  TempDatabase db;
  const auto ids = Populate(db.path());
  for (const char* kind : {"cloud", "primitives", "descriptor"}) {
    RawDatabase raw(db.path());
    const std::string original = raw.Blob(ids[1], kind);
    ASSERT_FALSE(original.empty());
    std::string flipped = original;
    flipped[flipped.size() / 2] ^= 0x01;  // a float bit: only the checksum can notice
    raw.SetBlob(ids[1], kind, flipped);

    auto store = KnowledgeStore::Open(db.path());
    ASSERT_TRUE(store.ok()) << store.status().ToString();  // the file itself is sound
    auto all = (*store)->LoadAll();
    ExpectDataLossNaming(all.status(), ids[1]);
    EXPECT_NE(all.status().message().find(kind), std::string::npos) << all.status().message();
    ExpectDataLossNaming((*store)->Get(ids[1]).status(), ids[1]);
    auto intact = (*store)->Get(ids[2]);  // the others still load
    ASSERT_TRUE(intact.ok());
    EXPECT_TRUE(intact->has_value());
    raw.SetBlob(ids[1], kind, original);
  }
  auto store = KnowledgeStore::Open(db.path());
  ASSERT_TRUE(store.ok());
  EXPECT_TRUE((*store)->LoadAll().ok());  // restored
}

TEST(KnowledgeStoreCorruption, TruncatedOrGarbageBlobsWithForgedChecksumsNeverCrash) {
  TempDatabase db;
  const auto ids = Populate(db.path());
  std::mt19937 rng(3);
  for (const char* kind : {"cloud", "primitives", "descriptor"}) {
    RawDatabase raw(db.path());
    const std::string original = raw.Blob(ids[0], kind);
    std::vector<std::string> hostile = {"", original.substr(0, original.size() / 2),
                                        original.substr(0, 3), std::string(4, '\xFF'),
                                        original + "trailing"};
    for (int i = 0; i < 20; ++i) {
      std::string garbage(rng() % 300, '\0');
      for (char& c : garbage) c = static_cast<char>(rng());
      hostile.push_back(garbage);
    }
    for (const std::string& bytes : hostile) {
      raw.SetBlob(ids[0], kind, bytes, Crc32(bytes));
      auto store = KnowledgeStore::Open(db.path());
      ASSERT_TRUE(store.ok());
      auto got = (*store)->Get(ids[0]);
      if (!got.ok()) ExpectDataLossNaming(got.status(), ids[0]);
    }
    raw.SetBlob(ids[0], kind, original, Crc32(original));
  }
}

TEST(KnowledgeStoreCorruption, MissingBlobOrUnknownVersionIsReported) {
  TempDatabase db;
  const auto ids = Populate(db.path());
  {
    RawDatabase raw(db.path());
    raw.Exec("DELETE FROM representations WHERE kind='descriptor' AND instance_id=" +
             std::to_string(ids[2]));
  }
  {
    auto store = KnowledgeStore::Open(db.path());
    ASSERT_TRUE(store.ok());
    ExpectDataLossNaming((*store)->LoadAll().status(), ids[2]);
  }
  {
    RawDatabase raw(db.path());
    raw.Exec("UPDATE representations SET format_version=7 WHERE kind='cloud' AND instance_id=" +
             std::to_string(ids[0]));
  }
  auto store = KnowledgeStore::Open(db.path());
  ASSERT_TRUE(store.ok());
  auto got = (*store)->Get(ids[0]);
  EXPECT_EQ(got.status().code(), core::StatusCode::kFailedPrecondition);
  EXPECT_NE(got.status().message().find("instance " + std::to_string(ids[0])), std::string::npos);
}

// Overwrites the start of the root page of table or index `name` with garbage (not a b-tree
// page type, nonsense cell counts), after moving the WAL's pages into the file.
void DamageRootPage(const std::string& path, const std::string& name) {
  std::int64_t root = 0, page_size = 0;
  {
    RawDatabase raw(path);
    root = raw.QueryInt("SELECT rootpage FROM sqlite_schema WHERE name='" + name + "'");
    page_size = raw.QueryInt("PRAGMA page_size");
    raw.Exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  ASSERT_GT(root, 1);
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp((root - 1) * page_size);
  const std::string garbage(64, '\x7F');
  file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
}

TEST(KnowledgeStoreCorruption, DamagedPageFailsQuickCheckAtOpen) {
  TempDatabase db;
  Populate(db.path());
  DamageRootPage(db.path(), "instance_labels");
  auto store = KnowledgeStore::Open(db.path());
  EXPECT_EQ(store.status().code(), core::StatusCode::kDataLoss) << store.status().ToString();
  StoreOptions unchecked;
  unchecked.quick_check_on_open = false;  // opening without the check succeeds; reading fails
  auto opened = KnowledgeStore::Open(db.path(), unchecked);
  ASSERT_TRUE(opened.ok()) << opened.status().ToString();
  EXPECT_FALSE((*opened)->LoadAll().ok());
  EXPECT_EQ((*opened)->IntegrityCheck().code(), core::StatusCode::kDataLoss);
}

// check_while_loading: the damage is in an index the load never reads, so only quick_check can
// find it; Open returns before the check ends, the load returns its DataLoss, and no write is
// let into the damaged file. The same file opened with the check first fails at Open.
TEST(KnowledgeStoreCorruption, CheckWhileLoadingFailsTheLoadAndEveryWrite) {
  TempDatabase db;
  Populate(db.path());
  DamageRootPage(db.path(), "instance_labels_by_label");
  EXPECT_EQ(KnowledgeStore::Open(db.path()).status().code(), core::StatusCode::kDataLoss);
  StoreOptions beside;
  beside.check_while_loading = true;
  auto store = KnowledgeStore::Open(db.path(), beside);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  const core::Status loaded = (*store)->LoadAllWithoutClouds().status();
  EXPECT_EQ(loaded.code(), core::StatusCode::kDataLoss) << loaded.ToString();
  EXPECT_NE(loaded.message().find("quick_check"), std::string::npos) << loaded.message();
  EXPECT_EQ((*store)->SetMarker("seed", "done").code(), core::StatusCode::kDataLoss);
  EXPECT_EQ((*store)->CommitTeach(StorePlan(), MakeInstance(9, {"rigid"}), {}, {}).status().code(),
            core::StatusCode::kDataLoss);
}

TEST(KnowledgeStoreCorruption, CheckWhileLoadingLoadsWhatTheCheckFirstLoads) {
  TempDatabase db;
  Populate(db.path());
  auto checked_first = KnowledgeStore::Open(db.path());
  ASSERT_TRUE(checked_first.ok()) << checked_first.status().ToString();
  auto reference = (*checked_first)->LoadAll();
  ASSERT_TRUE(reference.ok()) << reference.status().ToString();
  checked_first->reset();
  StoreOptions beside;
  beside.check_while_loading = true;
  auto store = KnowledgeStore::Open(db.path(), beside);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  auto loaded = (*store)->LoadAll();
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  ASSERT_EQ(loaded->size(), reference->size());
  for (std::size_t i = 0; i < loaded->size(); ++i) {
    EXPECT_EQ(InstanceChecksum((*loaded)[i]), InstanceChecksum((*reference)[i]));
  }
  EXPECT_TRUE((*store)->SetMarker("seed", "done").ok());  // writes go through once it passed
}

TEST(KnowledgeStoreCorruption, FindLoadedInOrderFindsWhatFindLoadedFinds) {
  std::vector<StoredInstance> loaded(50);
  for (std::size_t i = 0; i < loaded.size(); ++i) loaded[i].instance.id = 3 * (i + 1);
  std::vector<core::InstanceId> ascending, descending;
  for (core::InstanceId id = 0; id <= 160; ++id) ascending.push_back(id);
  descending.assign(ascending.rbegin(), ascending.rend());
  std::mt19937 rng(5);
  std::vector<core::InstanceId> shuffled = ascending;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  for (const auto* order : {&ascending, &descending, &shuffled}) {
    std::size_t cursor = 0;
    for (core::InstanceId id : *order) {
      EXPECT_EQ(FindLoadedInOrder(loaded, id, &cursor), FindLoaded(loaded, id)) << "id " << id;
    }
  }
  std::vector<StoredInstance> none;
  std::size_t cursor = 0;
  EXPECT_EQ(FindLoadedInOrder(none, 3, &cursor), nullptr);
}

}  // namespace
}  // namespace affordance::storage
