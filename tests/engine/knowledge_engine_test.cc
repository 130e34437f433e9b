// engine::KnowledgeEngine without any transport: a real SQLite file, the real OSD object clouds
// of tests/data/osd_sample (ground-truth labels from its manifest), and a real scene frame.
#include "engine/knowledge_engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <set>
#include <string>

#include "config/manifest.h"
#include "core/io/cloud_reader.h"
#include "engine/sha256.h"
#include "storage/knowledge_store.h"

namespace affordance::engine {
namespace {

const std::string kSample = std::string(TEST_DATA_DIR) + "/osd_sample/";

core::Cloud ReadOrDie(const std::string& path) {
  auto cloud = core::ReadCloudFile(path);
  EXPECT_TRUE(cloud.ok()) << path << ": " << cloud.status().ToString();
  return cloud.ok() ? std::move(cloud).value() : core::Cloud();
}

// A store directory of its own per test, removed at the end.
class EngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("engine_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    config_.store_path = (dir_ / "kb.db").string();
    config_.backup_directory = (dir_ / "backups").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<KnowledgeEngine> Open(storage::StoreOptions options = {}) {
    auto store = storage::KnowledgeStore::Open(config_.store_path, options);
    EXPECT_TRUE(store.ok()) << store.status().ToString();
    if (!store.ok()) return nullptr;
    auto engine = std::make_unique<KnowledgeEngine>(config_, std::move(store).value());
    EXPECT_TRUE(engine->Load().ok());
    engine->SetServing();
    return engine;
  }

  // Teaches every row of the sample manifest; returns the ids stored.
  std::vector<core::InstanceId> TeachManifest(KnowledgeEngine* engine) {
    auto entries = config::ReadManifestFile(kSample + "manifest.csv");
    EXPECT_TRUE(entries.ok());
    std::vector<core::InstanceId> ids;
    for (const config::ManifestEntry& entry : *entries) {
      TeachInput input;
      input.cloud = ReadOrDie(entry.file);
      input.labels = entry.labels;
      input.metadata.name = std::filesystem::path(entry.file).filename().string();
      input.metadata.content_sha256 = FileSha256(entry.file);
      auto taught = engine->Teach(std::move(input), {});
      EXPECT_TRUE(taught.ok()) << entry.file << ": " << taught.status().ToString();
      if (taught.ok() && taught->stored) ids.push_back(taught->id);
    }
    return ids;
  }

  std::filesystem::path dir_;
  server::DaemonConfig config_;
};

TEST_F(EngineTest, ClassifiesHeldOutObjectsWithTheirGroundTruthLabel) {
  auto engine = Open();
  ASSERT_EQ(TeachManifest(engine.get()).size(), 8u);  // k-NN keeps every instance
  auto heldout = config::ReadManifestFile(kSample + "heldout.csv");
  ASSERT_TRUE(heldout.ok());
  for (const config::ManifestEntry& entry : *heldout) {
    ClassifyInput input;
    input.cloud = ReadOrDie(entry.file);
    auto answer = engine->Classify(std::move(input), {});
    ASSERT_TRUE(answer.ok()) << answer.status().ToString();
    ASSERT_FALSE(answer->classification.labels.empty());
    EXPECT_EQ(answer->classification.labels.front().label, entry.labels.front()) << entry.file;
    ASSERT_TRUE(answer->classification.open_set.has_value()) << "configured learner: calibrated";
    EXPECT_GT(answer->object_points, 0u);
    EXPECT_LE(answer->object_points, answer->preprocessed_points);
    EXPECT_LE(answer->preprocessed_points, answer->input_points);
  }
}

TEST_F(EngineTest, TaughtInstancesAreDurableAcrossAReopen) {
  std::vector<core::InstanceId> ids;
  {
    auto engine = Open();
    ids = TeachManifest(engine.get());
    engine->Close();
  }
  auto reopened = Open();
  EXPECT_EQ(reopened->size(), ids.size());
  auto page = reopened->List({});
  ASSERT_TRUE(page.ok());
  std::vector<core::InstanceId> listed;
  for (const InstanceEntry& e : page->entries) listed.push_back(e.instance->id);
  EXPECT_EQ(listed, ids);
  EXPECT_EQ(page->entries.front().metadata.name, "learn8_obj2.pcd");
  EXPECT_EQ(page->entries.front().metadata.content_sha256, FileSha256(kSample + "learn8_obj2.pcd"));
}

// The store keeps each stored instance's cloud as taught (every point, colours included), read
// back here with the project's PCD reader against the file taught, across a reopen, and drops
// it with the instance.
TEST_F(EngineTest, TaughtCloudIsTheFileTaughtPointForPointAcrossAReopen) {
  const core::Cloud file = ReadOrDie(kSample + "learn9_obj1.pcd");
  core::InstanceId id = 0;
  {
    auto engine = Open();
    TeachInput input;
    input.cloud = file;
    input.labels = {"box"};
    input.force_store = true;
    auto taught = engine->Teach(std::move(input), {});
    ASSERT_TRUE(taught.ok()) << taught.status().ToString();
    id = taught->id;
    engine->Close();
  }
  auto engine = Open();
  auto pcd = engine->TaughtCloud(id);
  ASSERT_TRUE(pcd.ok()) << pcd.status().ToString();
  auto cloud = core::ReadPcd(*pcd);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  ASSERT_EQ(cloud->size(), file.size());
  EXPECT_EQ(cloud->width, file.width);
  EXPECT_EQ(cloud->height, file.height);
  EXPECT_EQ(cloud->rgb, file.rgb);
  for (std::size_t i = 0; i < file.size(); ++i) ASSERT_EQ(cloud->points[i], file.points[i]) << i;
  EXPECT_LT(engine->Get(id)->instance->representation.cloud.size(), file.size());  // downsampled
  EXPECT_EQ(engine->TaughtCloud(id + 1).status().code(), core::StatusCode::kNotFound);
  ASSERT_TRUE(engine->Forget({id, false}).ok());
  EXPECT_EQ(engine->TaughtCloud(id).status().code(), core::StatusCode::kNotFound);
}

TEST_F(EngineTest, CallsOutsideServingAreUnavailable) {
  auto store = storage::KnowledgeStore::Open(config_.store_path);
  ASSERT_TRUE(store.ok());
  KnowledgeEngine engine(config_, std::move(store).value());
  ClassifyInput input;
  input.cloud = ReadOrDie(kSample + "learn9_obj1.pcd");
  EXPECT_EQ(engine.Classify(input, {}).status().code(), core::StatusCode::kUnavailable);
  EXPECT_FALSE(engine.GetStatus().serving);
  ASSERT_TRUE(engine.Load().ok());
  engine.SetServing();
  EXPECT_TRUE(engine.GetStatus().serving);
  engine.BeginShutdown();
  EXPECT_EQ(engine.List({}).status().code(), core::StatusCode::kUnavailable);
  EXPECT_EQ(engine.Forget({core::InstanceId{1}, false}).status().code(),
            core::StatusCode::kUnavailable);
}

TEST_F(EngineTest, BadTeachInputIsRefusedBeforeAnythingIsStored) {
  auto engine = Open();
  const core::Cloud cloud = ReadOrDie(kSample + "learn9_obj1.pcd");
  const struct {
    std::vector<std::string> labels;
    std::string name;
    const char* says;
  } bad[] = {
      {{}, "", "at least one label"},
      {{"box", "a b"}, "", "characters outside"},
      {{std::string(65, 'x')}, "", "longer than 64"},
      {{"unknown"}, "", "reserved answer"},
      {{"box"}, "two\nlines", "control characters"},
      {{"box"}, std::string(300, 'n'), "at most 256"},
  };
  for (const auto& b : bad) {
    TeachInput input;
    input.cloud = cloud;
    input.labels = b.labels;
    input.metadata.name = b.name;
    auto taught = engine->Teach(std::move(input), {});
    ASSERT_FALSE(taught.ok()) << b.says;
    EXPECT_EQ(taught.status().code(), core::StatusCode::kInvalidArgument);
    EXPECT_NE(taught.status().message().find(b.says), std::string::npos)
        << taught.status().message();
  }
  EXPECT_EQ(engine->size(), 0u);
  TeachInput empty_cloud;
  empty_cloud.labels = {"box"};
  EXPECT_EQ(engine->Teach(std::move(empty_cloud), {}).status().code(),
            core::StatusCode::kInvalidArgument);
}

TEST_F(EngineTest, SkipDuplicateAnswersTheInstanceWithTheSameContent) {
  auto engine = Open();
  const auto ids = TeachManifest(engine.get());
  TeachInput again;
  again.cloud = ReadOrDie(kSample + "learn11_obj2.pcd");
  again.labels = {"box"};
  again.metadata.content_sha256 = FileSha256(kSample + "learn11_obj2.pcd");
  again.skip_duplicate = true;
  auto answer = engine->Teach(std::move(again), {});
  ASSERT_TRUE(answer.ok());
  EXPECT_EQ(answer->duplicate_of, ids[1]);  // learn11_obj2 is the manifest's second row
  EXPECT_FALSE(answer->stored);
  EXPECT_EQ(engine->size(), ids.size());
}

TEST_F(EngineTest, ForgetsByIdAndByLabelAndNamesWhatADryRunWould) {
  auto engine = Open();
  const auto ids = TeachManifest(engine.get());
  auto dry = engine->Forget({std::string("cylinder"), true});
  ASSERT_TRUE(dry.ok());
  EXPECT_EQ(dry->size(), 4u);
  EXPECT_EQ(engine->size(), 8u) << "a dry run removes nothing";
  auto removed = engine->Forget({std::string("cylinder"), false});
  ASSERT_TRUE(removed.ok());
  EXPECT_EQ(*removed, *dry);
  EXPECT_EQ(engine->GetStatus().labels, (std::map<std::string, int>{{"box", 4}}));
  auto one = engine->Forget({ids.front(), false});
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(*one, std::vector<core::InstanceId>{ids.front()});
  EXPECT_EQ(engine->Get(ids.front()).status().code(), core::StatusCode::kNotFound);
  EXPECT_EQ(engine->Forget({ids.front(), false}).status().code(), core::StatusCode::kNotFound);
  EXPECT_EQ(engine->Forget({std::string("cylinder"), false}).status().code(),
            core::StatusCode::kNotFound);
  EXPECT_EQ(engine->Forget({std::string("bad label!"), false}).status().code(),
            core::StatusCode::kInvalidArgument);
  EXPECT_EQ(engine->Forget({}).status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(engine->size(), 3u);
}

TEST_F(EngineTest, ListsInPagesOfAscendingIds) {
  auto engine = Open();
  const auto ids = TeachManifest(engine.get());
  std::vector<core::InstanceId> seen;
  ListRequest request;
  request.label = "box";
  request.page_size = 3;
  for (int pages = 0; pages < 10; ++pages) {
    auto page = engine->List(request);
    ASSERT_TRUE(page.ok());
    EXPECT_EQ(page->total, 4);
    for (const InstanceEntry& e : page->entries) seen.push_back(e.instance->id);
    if (page->next_page_token.empty()) break;
    request.page_token = page->next_page_token;
  }
  EXPECT_EQ(seen, std::vector<core::InstanceId>(ids.begin(), ids.begin() + 4));
  request.page_token = "12x";
  EXPECT_EQ(engine->List(request).status().code(), core::StatusCode::kInvalidArgument);
  request.page_token.clear();
  request.page_size = -1;
  EXPECT_EQ(engine->List(request).status().code(), core::StatusCode::kInvalidArgument);
}

TEST_F(EngineTest, OverridesAreCheckedAndAnsweredUncalibrated) {
  auto engine = Open();
  ClassifyInput input;
  input.cloud = ReadOrDie(kSample + "learn9_obj1.pcd");
  EXPECT_EQ(engine->Classify(input, {}).status().code(), core::StatusCode::kFailedPrecondition)
      << "empty knowledge base";
  EXPECT_EQ(engine->CheckClassifiable({}).code(), core::StatusCode::kFailedPrecondition);
  TeachManifest(engine.get());
  EXPECT_TRUE(engine->CheckClassifiable({}).ok());
  EXPECT_EQ(engine->CheckClassifiable({"no-such-similarity", 0}).code(),
            core::StatusCode::kInvalidArgument);
  // The message names what would be accepted.
  EXPECT_NE(engine->CheckClassifiable({"no-such-similarity", 0}).message().find("primgeom-types"),
            std::string::npos);
  EXPECT_EQ(engine->CheckClassifiable({"", 1001}).code(), core::StatusCode::kInvalidArgument);
  input.overrides = {"primgeom-heuristic", 1};
  auto answer = engine->Classify(input, {});
  ASSERT_TRUE(answer.ok()) << answer.status().ToString();
  EXPECT_FALSE(answer->classification.open_set.has_value());
  EXPECT_EQ(answer->classification.labels.front().label, "box");
}

TEST_F(EngineTest, CancellationIsCancelledAndShutdownIsUnavailable) {
  auto engine = Open();
  TeachManifest(engine.get());
  ClassifyInput input;
  input.cloud = ReadOrDie(kSample + "learn9_obj1.pcd");
  // The configured cascade polls the cancellation in both of its passes (descriptor shortlist,
  // then the rerank), so a shutdown begun during the first is seen in the second.
  EXPECT_EQ(engine->Classify(input, [] { return true; }).status().code(),
            core::StatusCode::kCancelled);
  std::atomic<bool> stop_now{false};
  auto cancel_after_shutdown = [&] {
    if (!stop_now.exchange(true)) engine->BeginShutdown();
    return false;
  };
  EXPECT_EQ(engine->Classify(input, cancel_after_shutdown).status().code(),
            core::StatusCode::kUnavailable);
}

TEST_F(EngineTest, AFailedCommitLeavesTheKnowledgeBaseAsItWas) {
  {
    auto engine = Open();
    TeachManifest(engine.get());
  }
  storage::StoreOptions read_only;
  read_only.read_only = true;
  auto engine = Open(read_only);
  const EngineStatus before = engine->GetStatus();
  TeachInput input;
  input.cloud = ReadOrDie(kSample + "learn9_obj1.pcd");
  input.labels = {"box"};
  EXPECT_EQ(engine->Teach(std::move(input), {}).status().code(),
            core::StatusCode::kFailedPrecondition);
  const EngineStatus after = engine->GetStatus();
  EXPECT_EQ(after.instances, before.instances);
  EXPECT_EQ(after.labels, before.labels);
  EXPECT_EQ(engine->Forget({std::string("box"), false}).status().code(),
            core::StatusCode::kFailedPrecondition);
  EXPECT_EQ(engine->size(), before.instances);
}

TEST_F(EngineTest, BackupIsACompleteStoreInTheBackupDirectory) {
  auto engine = Open();
  const auto ids = TeachManifest(engine.get());
  auto backup = engine->Backup();
  ASSERT_TRUE(backup.ok()) << backup.status().ToString();
  EXPECT_EQ(std::filesystem::path(backup->path).parent_path(), dir_ / "backups");
  EXPECT_EQ(backup->size_bytes,
            static_cast<std::int64_t>(std::filesystem::file_size(backup->path)));
  storage::StoreOptions read_only;
  read_only.read_only = true;
  auto copy = storage::KnowledgeStore::Open(backup->path, read_only);
  ASSERT_TRUE(copy.ok());
  EXPECT_EQ((*copy)->Count().value(), static_cast<std::int64_t>(ids.size()));
  auto second = engine->Backup();
  ASSERT_TRUE(second.ok());
  EXPECT_NE(second->path, backup->path) << "the engine never overwrites a backup";
}

TEST_F(EngineTest, SeedsAnEmptyBaseOnceAndRedoesAnInterruptedSeed) {
  const std::string manifest = kSample + "manifest.csv";
  const std::atomic<bool> never{false};
  {
    auto engine = Open();
    ASSERT_TRUE(engine->SeedIfEmpty(manifest, never).ok());
    EXPECT_EQ(engine->size(), 8u);
    ASSERT_TRUE(engine->SeedIfEmpty(manifest, never).ok());
    EXPECT_EQ(engine->size(), 8u) << "a seeded base is not seeded again";
  }
  {
    auto store = storage::KnowledgeStore::Open(config_.store_path);
    ASSERT_TRUE(store.ok());
    ASSERT_TRUE((*store)->SetMarker("seed", "pending").ok());  // as a start killed mid-seed
  }
  auto engine = Open();
  ASSERT_TRUE(engine->SeedIfEmpty(manifest, never).ok());
  EXPECT_EQ(engine->size(), 8u) << "the partial seed is discarded, not doubled";
  const std::atomic<bool> stop{true};
  auto fresh_dir = dir_ / "other.db";
  config_.store_path = fresh_dir.string();
  auto other = Open();
  EXPECT_EQ(other->SeedIfEmpty(manifest, stop).code(), core::StatusCode::kCancelled);
}

TEST_F(EngineTest, ClassifiesEveryObjectOfARealFrame) {
  auto engine = Open();
  TeachManifest(engine.get());
  const core::Cloud frame = ReadOrDie(std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd");
  auto scene = engine->ClassifyScene(frame, {}, {});
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  EXPECT_TRUE(scene->has_support) << "the table";
  EXPECT_EQ(scene->input_points, frame.size());
  ASSERT_FALSE(scene->objects.empty());
  std::set<std::uint32_t> claimed;
  for (const SceneObjectResult& object : scene->objects) {
    for (std::uint32_t i : object.object.indices) {
      EXPECT_LT(i, frame.size());
      EXPECT_TRUE(claimed.insert(i).second) << "a point belongs to one object";
    }
    if (object.error.ok()) {
      ASSERT_TRUE(object.classification.has_value());
      EXPECT_FALSE(object.classification->labels.empty());
    }
  }
  EXPECT_EQ(engine->ClassifyScene(core::Cloud(), {}, {}).status().code(),
            core::StatusCode::kInvalidArgument);
}

// A whole raw frame handed over as one object is unlike the sample's objects: answered unknown,
// it is kept for review (the object as described), and teaching it records where it came from.
TEST_F(EngineTest, AnUncertainAnswerIsKeptForReviewAndTeachingItKeepsItsProvenance) {
  auto engine = Open();
  TeachManifest(engine.get());
  ClassifyInput input;
  input.cloud = ReadOrDie(std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd");
  auto answer = engine->Classify(std::move(input), {});
  ASSERT_TRUE(answer.ok()) << answer.status().ToString();
  ASSERT_TRUE(answer->classification.open_set.has_value());
  EXPECT_TRUE(answer->classification.open_set->rejected);

  auto reviews = engine->ListReviews();
  ASSERT_TRUE(reviews.ok());
  ASSERT_EQ(reviews->size(), 1u);
  const ReviewSummary kept = reviews->front();
  EXPECT_EQ(kept.answer, "unknown");
  EXPECT_EQ(kept.origin, "classify");
  EXPECT_EQ(kept.points, answer->object_points);
  EXPECT_EQ(kept.nearest_label, answer->classification.open_set->nearest_label);
  ASSERT_FALSE(kept.guesses.empty());
  EXPECT_EQ(kept.guesses.front().label, answer->classification.labels.front().label);

  // An answer the overrides leave uncalibrated is not judged, so it is not kept.
  ClassifyInput overridden;
  overridden.cloud = ReadOrDie(std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd");
  overridden.overrides.k = 3;
  ASSERT_TRUE(engine->Classify(std::move(overridden), {}).ok());
  EXPECT_EQ(engine->ListReviews()->size(), 1u);

  auto taught = engine->TeachReview(kept.id, {"table_scene"}, {});
  ASSERT_TRUE(taught.ok()) << taught.status().ToString();
  ASSERT_TRUE(taught->stored);  // k-NN keeps every instance
  auto entry = engine->Get(taught->id);
  ASSERT_TRUE(entry.ok());
  EXPECT_EQ(entry->metadata.source, "review:" + std::to_string(kept.id) + " (classify)");
  EXPECT_NE(entry->metadata.note.find("answered unknown"), std::string::npos)
      << entry->metadata.note;
  EXPECT_EQ(entry->instance->labels, std::vector<std::string>{"table_scene"});
  EXPECT_TRUE(engine->ListReviews()->empty());
  EXPECT_EQ(engine->TeachReview(kept.id, {"again"}, {}).status().code(),
            core::StatusCode::kNotFound);
  EXPECT_EQ(engine->DropReview(kept.id).code(), core::StatusCode::kNotFound);
}

}  // namespace
}  // namespace affordance::engine
