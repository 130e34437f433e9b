// KnowledgeEngine: life cycle, loading and seeding, status and backups.
#include "engine/knowledge_engine.h"

#include <spdlog/spdlog.h>

#include <ctime>
#include <filesystem>
#include <limits>
#include <mutex>

#include "config/manifest.h"
#include "core/io/cloud_reader.h"
#include "core/util/printable.h"
#include "engine/calibration_state.h"
#include "engine/ms_since.h"
#include "engine/sha256.h"
#include "storage/postgres_locator.h"

namespace affordance::engine {

KnowledgeEngine::KnowledgeEngine(server::DaemonConfig config,
                                 std::unique_ptr<storage::KnowledgeStore> store)
    : config_(std::move(config)),
      store_(std::move(store)),
      learner_(config_.learner),
      calibration_(config_.open_set),
      reviews_(config_.review, store_.get()),
      review_writer_(&reviews_, static_cast<std::size_t>(config_.review.max_entries)) {}

KnowledgeEngine::~KnowledgeEngine() { Close(); }

core::Status KnowledgeEngine::Load() {
  // The change sequence first: whatever is committed while loading is applied after (CatchUp;
  // applying what LoadAll already read changes nothing).
  AFF_ASSIGN_OR_RETURN(const storage::ChangeBatch head,
                       store_->ChangesSince(std::numeric_limits<std::int64_t>::max()));
  // The similarities other than ICP read no cloud: serve without them (they are most of the
  // bytes) and read them in the background.
  const bool defer_clouds = !learner_.ReadsClouds(&config_.learner);
  AFF_ASSIGN_OR_RETURN(std::vector<storage::StoredInstance> stored,
                       defer_clouds ? store_->LoadAllWithoutClouds() : store_->LoadAll());
  AFF_ASSIGN_OR_RETURN(const storage::LearnerState state, store_->LoadLearnerState());
  {
    std::unique_lock lock(mutex_);
    for (storage::StoredInstance& s : stored) {
      metadata_[s.instance.id] = s.metadata;
      calibration_.SetGroup(s.instance.id, ProvenanceGroup(s.metadata));
      if (defer_clouds) pending_cloud_points_[s.instance.id] = s.stored_cloud_points;
      learner_.Add(std::move(s.instance));
    }
    learner_.RestoreState(state.class_counts, state.taught);
    LoadCalibration(*store_, learner_, &calibration_);
    applied_seq_ = head.latest_seq;
    SkipOwnCommitsLocked();  // a calibration LoadCalibration saved
    ++generation_;
  }
  if (defer_clouds && !stored.empty()) {
    {
      std::lock_guard lock(clouds_mutex_);
      clouds_pending_ = true;
    }
    clouds_stop_ = false;
    cloud_loader_ = std::thread([this] { LoadCloudsLoop(); });
  }
  AFF_RETURN_IF_ERROR(CatchUp());
  LoadReviews();
  return core::Status::Ok();
}

core::Status KnowledgeEngine::SeedIfEmpty(const std::string& manifest_path,
                                          const std::atomic<bool>& stop) {
  if (manifest_path.empty()) return core::Status::Ok();
  // Seeding is all or nothing: a "pending" marker is set before the first instance and cleared
  // after the last, so a start that finds it set discards the partial seed and seeds again.
  AFF_ASSIGN_OR_RETURN(const std::string marker, store_->GetMarker("seed"));
  if (marker == "pending") {
    AFF_RETURN_IF_ERROR(DiscardPartialSeed());
  } else if (size() > 0) {
    return core::Status::Ok();
  }
  AFF_ASSIGN_OR_RETURN(const std::vector<config::ManifestEntry> entries,
                       config::ReadManifestFile(manifest_path));
  AFF_RETURN_IF_ERROR(store_->SetMarker("seed", "pending"));
  core::ReadLimits read_limits;
  read_limits.max_points = config_.limits.max_points;
  read_limits.max_bytes = config_.limits.max_cloud_bytes;
  const core::CancelFn cancelled = [&stop] { return stop.load(); };
  int stored = 0;
  for (const config::ManifestEntry& entry : entries) {
    if (stop) return core::Cancelled("seeding interrupted");
    auto cloud = core::ReadCloudFile(entry.file, read_limits);
    if (!cloud.ok()) {
      return core::Status(cloud.status().code(), entry.file + ": " + cloud.status().message());
    }
    storage::InstanceMetadata metadata;
    metadata.name = std::filesystem::path(entry.file).filename().string();
    metadata.source = "seed:" + manifest_path;
    metadata.content_sha256 = FileSha256(entry.file);
    auto outcome = TeachCloud(*cloud, entry.labels, metadata, /*force_store=*/true, cancelled);
    if (!outcome.ok()) {
      return core::Status(outcome.status().code(), entry.file + ": " + outcome.status().message());
    }
    stored += outcome->stored ? 1 : 0;
  }
  AFF_RETURN_IF_ERROR(store_->SetMarker("seed", ""));
  spdlog::info("seeded {} instances from {}", stored, manifest_path);
  return core::Status::Ok();
}

core::Status KnowledgeEngine::DiscardPartialSeed() {
  std::unique_lock lock(mutex_);
  std::vector<core::InstanceId> ids;
  for (const auto& instance : learner_.instances()) ids.push_back(instance->id);
  spdlog::warn("an earlier seed was interrupted: discarding its {} instances and seeding again",
               ids.size());
  AFF_RETURN_IF_ERROR(store_->Remove(ids).status());
  for (core::InstanceId id : ids) {
    learner_.Remove(id);
    metadata_.erase(id);
  }
  learner_.RestoreState({}, 0);
  SkipOwnCommitsLocked();
  ++generation_;
  return core::Status::Ok();
}

void KnowledgeEngine::Close() {
  follow_stop_ = true;
  clouds_stop_ = true;
  if (follower_.joinable()) follower_.join();
  if (cloud_loader_.joinable()) cloud_loader_.join();
  review_writer_.Stop();  // what is waiting is written before the store closes
  reviews_.Detach();
  std::unique_lock lock(mutex_);
  store_.reset();
}

std::size_t KnowledgeEngine::size() const {
  std::shared_lock lock(mutex_);
  return learner_.size();
}

core::Status KnowledgeEngine::CheckServing() const {
  switch (state_.load()) {
    case State::kServing:
      return core::Status::Ok();
    case State::kLoading:
      return core::Unavailable("the knowledge base is still loading");
    case State::kStopping:
      break;
  }
  return core::Unavailable("the daemon is shutting down");
}

core::CancelFn KnowledgeEngine::WithShutdown(const core::CancelFn& cancelled) const {
  return [this, cancelled] { return stopping() || (cancelled && cancelled()); };
}

core::Status KnowledgeEngine::ExplainStop(core::Status status) const {
  if (status.code() == core::StatusCode::kCancelled && stopping()) {
    return core::Unavailable("the daemon is shutting down");
  }
  return status;
}

EngineStatus KnowledgeEngine::GetStatus() const {
  EngineStatus status;
  status.serving = state_ == State::kServing;
  status.uptime_s = MsSince(started_) / 1000.0;
  status.schema_version = storage::KnowledgeStore::SchemaVersion();
  std::shared_lock lock(mutex_);
  status.learner = learner_.config();
  status.instances = learner_.size();
  status.labels = learner_.LabelCounts();
  if (store_) {
    status.store_path = store_->path();
    status.store_size_bytes = store_->SizeBytes();
  }
  status.store_error = StoreHealth().message();
  return status;
}

core::StatusOr<BackupResult> KnowledgeEngine::Backup() {
  AFF_RETURN_IF_ERROR(CheckServing());
  AFF_RETURN_IF_ERROR(CheckStoreReachable());
  if (config_.backup_directory.empty() && storage::IsPostgresLocator(config_.store_path)) {
    return core::FailedPrecondition(
        "a shared (PostgreSQL) store has no folder beside it for backups: set backup_directory "
        "in the daemon's configuration");
  }
  const auto start = std::chrono::steady_clock::now();
  auto written = BackupIntoDirectory();
  if (!written.ok()) {
    // The cause (paths, errno) stays in the daemon's log; the client learns only the class.
    spdlog::error("backup failed: {}", core::Printable(written.status().ToString(), 512));
    return core::Status(written.status().code() == core::StatusCode::kResourceExhausted
                            ? core::StatusCode::kResourceExhausted
                            : core::StatusCode::kInternal,
                        "backup failed; the daemon's log has the cause");
  }
  BackupResult result;
  result.path = *written;
  std::error_code error;
  result.size_bytes = static_cast<std::int64_t>(std::filesystem::file_size(*written, error));
  result.duration_ms = MsSince(start);
  return result;
}

core::StatusOr<std::string> KnowledgeEngine::BackupIntoDirectory() {
  const std::filesystem::path directory =
      config_.backup_directory.empty()
          ? std::filesystem::path(store_->path()).parent_path() / "backups"
          : std::filesystem::path(config_.backup_directory);
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) return core::Internal("cannot create " + directory.string() + ": " + error.message());
  // affordance-YYYYMMDDTHHMMSSZ-N.db: sortable by time; N makes names unique within a second.
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%SZ", &utc);
  for (int n = 1; n < 1000; ++n) {
    const std::string name = std::string("affordance-") + stamp + "-" + std::to_string(n) + ".db";
    const std::filesystem::path path = directory / name;
    if (std::filesystem::exists(path, error)) continue;
    // No lock: the store's backup uses its own connection and may run beside writes; the store
    // stays open until every call has finished (Close).
    const core::Status status = store_->Backup(path.string());
    if (status.code() == core::StatusCode::kFailedPrecondition) continue;  // taken meanwhile
    if (!status.ok()) return status;
    return path.string();
  }
  return core::Internal("no free backup name in " + directory.string());
}

}  // namespace affordance::engine
