// engine::KnowledgeEngine without any transport: a real SQLite file, the real OSD object clouds
// of tests/data/osd_sample (ground-truth labels from its manifest), and a real scene frame.
#include "engine/knowledge_engine.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <thread>

#include "config/manifest.h"
#include "core/io/cloud_reader.h"
#include "core/scene/scene.h"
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

  // Teaches every row of the sample manifest `copies` times with the source `source(file)`
  // (a mesh's views are near-duplicates of each other; here exact ones).
  void TeachCopies(KnowledgeEngine* engine, int copies,
                   const std::function<std::string(const std::string&)>& source) {
    auto entries = config::ReadManifestFile(kSample + "manifest.csv");
    ASSERT_TRUE(entries.ok());
    for (const config::ManifestEntry& entry : *entries)
      for (int c = 0; c < copies; ++c) {
        TeachInput input;
        input.cloud = ReadOrDie(entry.file);
        input.labels = entry.labels;
        input.force_store = true;
        input.metadata.source = source(entry.file);
        ASSERT_TRUE(engine->Teach(std::move(input), {}).ok()) << entry.file;
      }
  }
  // The open-set novelty ratio of each held-out sample object (< 1: rejected as too far).
  std::vector<double> HeldOutNoveltyRatios(KnowledgeEngine* engine) {
    auto heldout = config::ReadManifestFile(kSample + "heldout.csv");
    EXPECT_TRUE(heldout.ok());
    std::vector<double> ratios;
    for (const config::ManifestEntry& entry : *heldout) {
      ClassifyInput input;
      input.cloud = ReadOrDie(entry.file);
      auto answer = engine->Classify(std::move(input), {});
      EXPECT_TRUE(answer.ok() && answer->classification.open_set) << entry.file;
      if (answer.ok() && answer->classification.open_set)
        ratios.push_back(answer->classification.open_set->novelty_ratio);
    }
    return ratios;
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

// ClassifyScene describes and classifies the objects in parallel: every object's answer must be
// the one Classify gives for that object's points alone, in the segmentation's order.
TEST_F(EngineTest, EachSceneObjectsAnswerIsClassifyOfItsPoints) {
  auto engine = Open();
  TeachManifest(engine.get());
  const core::Cloud frame = ReadOrDie(std::string(TEST_DATA_DIR) + "/osd_scene/learn0.pcd");
  auto scene = engine->ClassifyScene(frame, {}, {});
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  ASSERT_GE(scene->objects.size(), 2u) << "several objects, so that threads share the work";
  auto segmentation = core::SegmentScene(frame, config_.scene);
  ASSERT_TRUE(segmentation.ok());
  ASSERT_EQ(segmentation->objects.size(), scene->objects.size());
  for (std::size_t k = 0; k < scene->objects.size(); ++k) {
    const SceneObjectResult& object = scene->objects[k];
    EXPECT_EQ(object.object.indices, segmentation->objects[k].indices) << "object " << k;
    ClassifyInput input;
    for (std::uint32_t i : object.object.indices) input.cloud.points.push_back(frame.points[i]);
    input.cloud.width = static_cast<std::uint32_t>(input.cloud.points.size());
    auto alone = engine->Classify(std::move(input), {});
    ASSERT_EQ(alone.ok(), object.error.ok()) << "object " << k;
    if (!alone.ok()) continue;
    ASSERT_TRUE(object.classification.has_value());
    const core::Classification& got = *object.classification;
    const core::Classification& want = alone->classification;
    ASSERT_EQ(got.labels.size(), want.labels.size()) << "object " << k;
    for (std::size_t l = 0; l < want.labels.size(); ++l) {
      EXPECT_EQ(got.labels[l].label, want.labels[l].label) << "object " << k;
      EXPECT_EQ(got.labels[l].score, want.labels[l].score) << "object " << k;
    }
    ASSERT_EQ(got.nearest.size(), want.nearest.size()) << "object " << k;
    for (std::size_t m = 0; m < want.nearest.size(); ++m) {
      EXPECT_EQ(got.nearest[m].id, want.nearest[m].id) << "object " << k;
      EXPECT_EQ(got.nearest[m].similarity, want.nearest[m].similarity) << "object " << k;
    }
    EXPECT_EQ(object.primitives.size(), alone->primitives.size()) << "object " << k;
  }
  EXPECT_GE(scene->describe_ms, scene->preprocess_ms + scene->features_ms - 1e-6);
}

// The held-out objects of the sample, read.
std::vector<core::Cloud> HeldOutClouds() {
  auto heldout = config::ReadManifestFile(kSample + "heldout.csv");
  EXPECT_TRUE(heldout.ok());
  std::vector<core::Cloud> clouds;
  if (heldout.ok()) {
    for (const config::ManifestEntry& entry : *heldout) clouds.push_back(ReadOrDie(entry.file));
  }
  return clouds;
}

std::vector<core::InstanceId> NearestIds(const core::Classification& c) {
  std::vector<core::InstanceId> ids;
  for (const core::Neighbour& n : c.nearest) ids.push_back(n.id);
  return ids;
}

// Load reads no cloud for the default cascade (its PrimGeom rerank aligns none): the clouds come
// in the background, Get answers the stored cloud meanwhile, and a Classify overriding the
// similarity to ICP answers as an engine configured for ICP, which loads every cloud first.
TEST_F(EngineTest, ServesBeforeTheCloudsAndAnswersIcpAsAFullLoadDoes) {
  std::vector<core::InstanceId> ids;
  {
    auto engine = Open();
    ids = TeachManifest(engine.get());
    engine->Close();
  }
  ASSERT_FALSE(ids.empty());
  const std::vector<core::Cloud> queries = HeldOutClouds();
  ASSERT_FALSE(queries.empty());
  std::vector<std::vector<core::InstanceId>> reference;
  {
    server::DaemonConfig icp = config_;
    icp.learner.similarity = core::SimilarityKind::kIcp;
    auto store = storage::KnowledgeStore::Open(config_.store_path);
    ASSERT_TRUE(store.ok());
    KnowledgeEngine engine(icp, std::move(store).value());
    ASSERT_TRUE(engine.Load().ok());
    engine.SetServing();
    for (const core::Cloud& cloud : queries) {
      ClassifyInput input;
      input.cloud = cloud;
      auto answer = engine.Classify(std::move(input), {});
      ASSERT_TRUE(answer.ok()) << answer.status().ToString();
      reference.push_back(NearestIds(answer->classification));
    }
  }
  auto stored = storage::KnowledgeStore::Open(config_.store_path);
  ASSERT_TRUE(stored.ok());
  auto all = (*stored)->LoadAll();
  ASSERT_TRUE(all.ok());

  auto engine = Open();
  for (const storage::StoredInstance& s : *all) {
    auto entry = engine->Get(s.instance.id);
    ASSERT_TRUE(entry.ok()) << entry.status().ToString();
    EXPECT_EQ(entry->instance->representation.cloud, s.instance.representation.cloud);
    EXPECT_EQ(entry->cloud_points, s.instance.representation.cloud.size());
  }
  for (std::size_t i = 0; i < queries.size(); ++i) {
    ClassifyInput input;
    input.cloud = queries[i];
    input.overrides.similarity = "icp";
    auto answer = engine->Classify(std::move(input), {});
    ASSERT_TRUE(answer.ok()) << answer.status().ToString();
    EXPECT_EQ(NearestIds(answer->classification), reference[i]) << "held-out object " << i;
  }
  auto page = engine->List({});
  ASSERT_TRUE(page.ok());
  for (const InstanceEntry& e : page->entries) {
    EXPECT_EQ(e.cloud_points, e.instance->representation.cloud.size()) << "loaded by now";
    EXPECT_GT(e.cloud_points, 0u);
  }
}

// A cloud blob failing its checksum: an ICP engine refuses to load, the default one serves and
// only the calls that align clouds fail, with the DataLoss naming the instance.
TEST_F(EngineTest, ADamagedCloudFailsOnlyTheCallsThatAlignClouds) {
  {
    auto engine = Open();
    ASSERT_FALSE(TeachManifest(engine.get()).empty());
    engine->Close();
  }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(config_.store_path.c_str(), &db), SQLITE_OK);
    EXPECT_EQ(sqlite3_exec(db,
                           "UPDATE representations SET crc32 = crc32 + 1 WHERE kind = 'cloud' AND "
                           "instance_id = (SELECT max(id) FROM instances)",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  server::DaemonConfig icp = config_;
  icp.learner.similarity = core::SimilarityKind::kIcp;
  auto store = storage::KnowledgeStore::Open(config_.store_path);
  ASSERT_TRUE(store.ok());
  KnowledgeEngine icp_engine(icp, std::move(store).value());
  EXPECT_EQ(icp_engine.Load().code(), core::StatusCode::kDataLoss);
  icp_engine.Close();

  auto engine = Open();
  const std::vector<core::Cloud> queries = HeldOutClouds();
  ASSERT_FALSE(queries.empty());
  ClassifyInput input;
  input.cloud = queries.front();
  EXPECT_TRUE(engine->Classify(input, {}).ok());
  input.overrides.similarity = "icp";
  auto aligned = engine->Classify(std::move(input), {});
  EXPECT_EQ(aligned.status().code(), core::StatusCode::kDataLoss);
  EXPECT_NE(aligned.status().message().find("'cloud' blob fails its CRC32 check"),
            std::string::npos)
      << aligned.status().message();
}

// A follower skips the engine's own commits (Teach, its calibration, Forget) instead of fetching
// them back, and still fetches, once, what another writer commits to the same store.
TEST_F(EngineTest, TheFollowerFetchesNoneOfItsOwnCommits) {
  auto engine = Open();
  engine->StartFollowing(std::chrono::milliseconds(20));
  const std::vector<core::InstanceId> ids = TeachManifest(engine.get());
  ASSERT_GE(ids.size(), 2u);
  ForgetRequest forget;
  forget.target = ids.back();
  ASSERT_TRUE(engine->Forget(forget).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // many rounds of the follower
  EXPECT_EQ(engine->FollowedBatches(), 0u);

  auto other = storage::KnowledgeStore::Open(config_.store_path);  // another writer
  ASSERT_TRUE(other.ok());
  auto copied = (*other)->Get(ids.front());
  ASSERT_TRUE(copied.ok() && copied->has_value());
  core::TeachPlan plan;
  plan.store = true;
  auto id = (*other)->CommitTeach(plan, (*copied)->instance, {}, {{}, 1});
  ASSERT_TRUE(id.ok()) << id.status().ToString();
  const std::size_t expected = ids.size();  // one forgotten, one added by the other writer
  for (int waited = 0; waited < 5000 && engine->size() != expected; waited += 10) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(engine->size(), expected);
  EXPECT_TRUE(engine->Get(*id).ok());
  EXPECT_EQ(engine->FollowedBatches(), 1u);
}

// An engine whose sequence is behind the change feed's window (the rows after it were pruned)
// reloads the whole base in one CatchUp: it then holds exactly what the store holds.
TEST_F(EngineTest, AFollowerBehindThePrunedWindowReloadsTheWholeBase) {
  std::vector<core::InstanceId> ids;
  {
    auto engine = Open();
    ids = TeachManifest(engine.get());
    engine->Close();
  }
  ASSERT_GE(ids.size(), 3u);
  auto engine = Open();  // follows nothing until CatchUp
  storage::StoreOptions narrow;
  narrow.change_window = 1;
  auto other = storage::KnowledgeStore::Open(config_.store_path, narrow);
  ASSERT_TRUE(other.ok());
  auto copied = (*other)->Get(ids.front());
  ASSERT_TRUE(copied.ok() && copied->has_value());
  core::TeachPlan plan;
  plan.store = true;
  std::vector<core::InstanceId> added;
  for (int i = 0; i < 3; ++i) {
    auto id = (*other)->CommitTeach(plan, (*copied)->instance, {}, {{}, 1});
    ASSERT_TRUE(id.ok()) << id.status().ToString();
    added.push_back(*id);
  }
  ASSERT_TRUE((*other)->Remove({ids[1], added[0]}).ok());
  auto pruned = (*other)->PruneChanges();
  ASSERT_TRUE(pruned.ok() && *pruned > 0);

  ASSERT_TRUE(engine->CatchUp().ok());
  EXPECT_EQ(engine->FollowedBatches(), 1u);
  auto stored = (*other)->ListIds({"", 0, 0});
  ASSERT_TRUE(stored.ok());
  auto page = engine->List({"", 1000, ""});
  ASSERT_TRUE(page.ok());
  std::vector<core::InstanceId> held;
  for (const InstanceEntry& e : page->entries) held.push_back(e.instance->id);
  EXPECT_EQ(held, *stored);
  EXPECT_EQ(engine->Get(ids[1]).status().code(), core::StatusCode::kNotFound);
  EXPECT_TRUE(engine->Get(added[2]).ok());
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

namespace affordance::engine {
namespace {

// The views of one mesh (source "mesh:<name> fnv1a64:<hash>") are one calibration group, taken
// from the stored provenance on Teach, on a follower and when a restart probes the base anew: a
// held-out probe leaves out the sibling views. Reference: the same copies taught as unrelated
// scans, whose probes each find a copy of themselves, so far more held-out objects look foreign.
TEST_F(EngineTest, MeshViewsAreOneCalibrationGroupOnTeachFollowAndRestart) {
  const auto mesh_source = [](const std::string& file) {
    return "mesh:" + std::filesystem::path(file).filename().string() + " fnv1a64:0123";
  };
  const std::string grouped_path = config_.store_path;
  std::vector<double> grouped;
  {
    auto engine = Open();
    auto follower = Open();
    follower->StartFollowing(std::chrono::milliseconds(20));
    TeachCopies(engine.get(), 3, mesh_source);
    grouped = HeldOutNoveltyRatios(engine.get());
    for (int waited = 0; waited < 5000 && follower->size() != engine->size(); waited += 10)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(follower->size(), 24u);
    EXPECT_EQ(HeldOutNoveltyRatios(follower.get()), grouped);
    engine->Close();
    follower->Close();
  }
  {  // Without the persisted calibration the restart probes every instance again.
    auto store = storage::KnowledgeStore::Open(grouped_path);
    ASSERT_TRUE(store.ok());
    ASSERT_TRUE((*store)->SetMarker("calibration", "").ok());
  }
  {
    auto reopened = Open();
    EXPECT_EQ(HeldOutNoveltyRatios(reopened.get()), grouped);
  }

  config_.store_path = (dir_ / "scans.db").string();
  auto scans = Open();
  TeachCopies(scans.get(), 3, [](const std::string&) { return std::string("scan"); });
  const std::vector<double> ungrouped = HeldOutNoveltyRatios(scans.get());
  ASSERT_EQ(grouped.size(), 4u);
  ASSERT_EQ(ungrouped.size(), 4u);
  int answered = 0;
  for (std::size_t i = 0; i < grouped.size(); ++i) {
    EXPECT_GT(grouped[i], ungrouped[i]) << i;
    EXPECT_LT(ungrouped[i], 1.0) << "copies of themselves make every held-out object foreign";
    answered += grouped[i] >= 1.0;
  }
  EXPECT_GE(answered, 3);
}

}  // namespace
}  // namespace affordance::engine
