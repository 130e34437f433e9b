#pragma once
// The knowledge base as a service, free of any transport (the split of TensorFlow Serving: this
// engine; a gRPC adapter in server/ that only converts messages and maps Status to wire codes;
// server::Daemon for the process's life). Owns the in-memory IB learner (Aha et al. 1991; the
// study's Section 3.1), loaded from the store at start-up so that Classify never touches the
// disk, its open-set calibration, and the store. A store backend plugs in under it.
//
// Locking: one std::shared_mutex. Classify, List, Get and Status take it shared. Teach describes
// the cloud and plans without the exclusive lock, then under it re-plans if the knowledge base
// changed meanwhile, commits to the store and applies to the learner, so that an acknowledged
// Teach is durable and visible. Forget is exclusive. ClassifyScene describes objects outside the
// lock and classifies one object at a time under the shared lock, so a Teach waits at most one
// object.
//
// Lifecycle: kLoading (calls are Unavailable) -> Load() [-> SeedIfEmpty()] -> SetServing() ->
// kServing -> BeginShutdown() -> kStopping (new calls Unavailable; running similarity loops see
// cancellation and answer Unavailable) -> Close().
//
// Fleets: daemons sharing one store (a PostgreSQL base) each follow it (StartFollowing): a
// thread waits on the store's change feed and applies what other daemons committed (instances
// added and removed, IB3 records, the learner state), so a Teach acknowledged by one daemon is
// answered by the others within the feed's wake-up. Each daemon decides IB2's "store it or not"
// on its own view: its in-memory base, which trails the database by at most that wake-up;
// concurrent teaching loses nothing (every acknowledged commit is in the database, and every
// daemon applies every commit), it may only keep an instance IB2 would have found redundant.
// A daemon's own commits are not fetched back (the store notes their sequences,
// TakeOwnCommits), and a follower whose sequence fell behind the store's pruned change window
// reloads the whole base once. While the store cannot be reached the engine is degraded:
// Classify, List and Get answer from memory, Teach, Forget and Backup answer Unavailable at
// once; the follower retries with backoff and catches up when the store is back.
//
// Errors: InvalidArgument for bad input (labels, metadata, options, clouds), NotFound, and
// FailedPrecondition when the knowledge base is empty; Cancelled when the caller's CancelFn turned
// true, Unavailable while loading or stopping; the store's own codes for storage failures.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <shared_mutex>
#include <string>
#include <thread>
#include <vector>

#include "config/daemon_config.h"
#include "core/learning/calibration.h"
#include "core/learning/learner.h"
#include "core/status.h"
#include "engine/engine_types.h"
#include "engine/review_queue.h"
#include "engine/review_writer.h"
#include "storage/knowledge_store.h"

namespace affordance::engine {

class KnowledgeEngine {
 public:
  KnowledgeEngine(server::DaemonConfig config, std::unique_ptr<storage::KnowledgeStore> store);
  ~KnowledgeEngine();
  KnowledgeEngine(const KnowledgeEngine&) = delete;
  KnowledgeEngine& operator=(const KnowledgeEngine&) = delete;

  // Loads every stored instance, the learner state and the calibration into memory. When the
  // configured similarity reads no cloud (storage's LoadAllWithoutClouds) the clouds are left in
  // the store and a background thread reads them in pages after Load; until it has, a call that
  // needs them (a Classify overriding the similarity to ICP) waits for it, and Get reads the
  // instance from the store.
  core::Status Load();
  // Teaches the manifest's objects (force_store) when the knowledge base is empty, or completes
  // a seed an earlier start left unfinished (all or nothing); Cancelled when `stop` turns true.
  core::Status SeedIfEmpty(const std::string& manifest_path, const std::atomic<bool>& stop);
  void SetServing() { state_ = State::kServing; }
  void BeginShutdown() { state_ = State::kStopping; }
  bool stopping() const { return state_ == State::kStopping; }
  // Unavailable unless serving (loading, or shutting down).
  core::Status CheckServing() const;
  // Stops following and closes the store; later calls that need it are Unavailable.
  void Close();
  // Follows the store's change feed from now on (after Load): waits at most `wait` per round,
  // so Close returns within about that long.
  void StartFollowing(std::chrono::milliseconds wait = std::chrono::milliseconds(250));
  // Applies what the store holds beyond what this engine has applied; the follower's step.
  core::Status CatchUp();
  // The store's last error when its last call failed (unreachable server), else OK.
  core::Status StoreHealth() const;
  // Batches of changes the engine fetched from the store and applied (CatchUp): other daemons'
  // commits only, since its own are skipped (diagnostics).
  std::uint64_t FollowedBatches() const;

  // Describe, plan (IB2/IB3 under the shared lock), then commit durably and apply.
  core::StatusOr<TeachResult> Teach(TeachInput input, const core::CancelFn& cancelled);
  core::StatusOr<ClassifyResult> Classify(ClassifyInput input, const core::CancelFn& cancelled);
  // What Classify and ClassifyScene check before touching a cloud (a caller that must capture
  // one first asks this before capturing): serving, overrides valid, knowledge base not empty.
  core::Status CheckClassifiable(const ClassifyOverrides& overrides) const;
  // InvalidArgument when `count` views (the first included) exceed fusion.max_views: callers
  // that decode views ask before decoding them.
  core::Status CheckViewCount(std::size_t count) const;
  // Segments the frame (core::SegmentScene), then describes and classifies every object.
  core::StatusOr<SceneResult> ClassifyScene(const core::Cloud& cloud,
                                            const ClassifyOverrides& overrides,
                                            const core::CancelFn& cancelled);
  // The ids forgotten (or that would be, with dry_run).
  core::StatusOr<std::vector<core::InstanceId>> Forget(const ForgetRequest& request);

  core::StatusOr<InstancePage> List(const ListRequest& request) const;
  core::StatusOr<InstanceEntry> Get(core::InstanceId id) const;
  // The cloud instance `id` was taught from (fused, when taught with views), as binary_compressed
  // PCD; NotFound when there is no such instance or the store kept no taught cloud for it.
  core::StatusOr<std::string> TaughtCloud(core::InstanceId id) const;
  // Answers in every state (monitoring must work while loading and under load).
  EngineStatus GetStatus() const;
  // A backup under config.backup_directory (default: backups/ beside the store) with a name the
  // engine picks. The cause of a failure goes to the log; the caller learns only its class.
  core::StatusOr<BackupResult> Backup();

  // The review queue (engine/review_queue.h): uncertain answers of Classify and ClassifyScene
  // are kept there; an operator teaches them (labels, provenance "review:ID") or drops them.
  core::StatusOr<std::vector<ReviewSummary>> ListReviews() const;
  core::StatusOr<ReviewItem> GetReview(std::int64_t id) const;
  // Teaches the item's cloud with `labels`, then removes it from the queue.
  core::StatusOr<TeachResult> TeachReview(std::int64_t id, std::vector<std::string> labels,
                                          const core::CancelFn& cancelled);
  core::Status DropReview(std::int64_t id);
  const server::ReviewConfig& review_config() const { return config_.review; }

  std::size_t size() const;
  // The lowest id of an instance taught from content with this SHA-256; 0 when none.
  core::InstanceId FindByContent(const std::string& sha256) const;

 private:
  enum class State { kLoading, kServing, kStopping };

  // The caller's cancellation or the engine's shutdown.
  core::CancelFn WithShutdown(const core::CancelFn& cancelled) const;
  // Cancelled while stopping -> Unavailable.
  core::Status ExplainStop(core::Status status) const;
  core::Status DiscardPartialSeed();
  core::StatusOr<std::optional<core::LearnerConfig>> OverrideFor(
      const ClassifyOverrides& overrides) const;
  // Learner::Classify under the shared lock, judged by the calibration when not overridden.
  core::StatusOr<core::Classification> ClassifyShared(
      const core::Representation& query, const std::optional<core::LearnerConfig>& override_config,
      const core::CancelFn& cancelled) const;
  // `first` and `views` fused into one cloud (core::FuseViews); `first` alone without views.
  core::StatusOr<core::Cloud> FuseInput(core::Cloud first, std::vector<core::Cloud> views,
                                        std::vector<core::ViewAlignment>* alignments,
                                        double* fuse_ms) const;
  core::StatusOr<TeachResult> TeachCloud(const core::Cloud& cloud, std::vector<std::string> labels,
                                         const storage::InstanceMetadata& metadata,
                                         bool force_store, const core::CancelFn& cancelled);
  // Commits under the exclusive lock (the caller holds it).
  core::StatusOr<TeachResult> CommitLocked(const core::TeachPlan& plan,
                                           core::Representation representation,
                                           const std::vector<std::string>& labels,
                                           const storage::InstanceMetadata& metadata);
  // Drops the ids from memory after the store removed them (the caller holds the lock).
  void ForgetLocked(const std::vector<core::InstanceId>& ids);
  core::StatusOr<std::string> BackupIntoDirectory();
  InstanceEntry EntryLocked(const std::shared_ptr<const core::Instance>& instance) const;
  void FollowLoop(std::chrono::milliseconds wait);
  // Reads the review queue from the store (a failure is logged; the queue then starts empty).
  void LoadReviews();
  // Keeps an uncertain answer for review; a failure is logged, never returned.
  void OfferForReview(const core::Points& object, const core::Classification& classification,
                      std::string origin);
  // Records the outcome of a store call for StoreHealth; passes `status` through.
  core::Status NoteStore(core::Status status) const;
  // Unavailable while following a store that is unreachable (writes fail fast instead of
  // timing out; the follower notices when it is back).
  core::Status CheckStoreReachable() const;
  // Applies `batch` (ids already held are skipped, so applying twice changes nothing) and the
  // store's learner state; the caller holds the exclusive lock.
  void ApplyChangesLocked(storage::ChangeBatch batch, const storage::LearnerState& state);
  // Advances applied_seq_ over this engine's own commits that follow it directly (what it
  // committed is in memory already), so the follower never fetches them back; the caller holds
  // the exclusive lock.
  void SkipOwnCommitsLocked();
  // The whole base as a batch ApplyChangesLocked applies (instances not held added, held ones
  // not stored removed, every record refreshed): the follower's step when the store pruned the
  // changes after its sequence. An own commit landing meanwhile may be dropped from memory for
  // one round; the next ChangesSince(latest_seq) brings it back.
  core::StatusOr<storage::ChangeBatch> ReloadBatch(std::int64_t latest_seq);

  // The background read of the clouds Load deferred; Close stops it.
  void LoadCloudsLoop();
  // OK at once unless `config` (the configured learner when empty) reads clouds that are still
  // being loaded: then waits for them (Cancelled when `cancelled` turns true; the loader's error
  // when it failed). Call without holding mutex_.
  core::Status AwaitClouds(const std::optional<core::LearnerConfig>& config,
                           const core::CancelFn& cancelled) const;

  const server::DaemonConfig config_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::atomic<State> state_{State::kLoading};

  mutable std::shared_mutex mutex_;
  std::unique_ptr<storage::KnowledgeStore> store_;  // guarded for writes
  core::Learner learner_;                           // guarded
  core::Calibration calibration_;                   // guarded; the open-set calibration of learner_
  std::map<core::InstanceId, storage::InstanceMetadata> metadata_;  // guarded
  std::uint64_t generation_ = 0;         // guarded; bumped by every knowledge base change
  std::int64_t applied_seq_ = 0;         // guarded; the store's change sequence applied in memory
  std::set<std::int64_t> own_commits_;   // guarded; own sequences beyond applied_seq_ + 1
  std::uint64_t followed_batches_ = 0;   // guarded
  std::size_t commits_since_prune_ = 0;  // guarded

  mutable std::mutex store_health_mutex_;
  mutable core::Status store_health_;  // guarded by store_health_mutex_
  std::atomic<bool> follow_stop_{false};
  std::atomic<bool> following_{false};
  std::thread follower_;
  ReviewQueue reviews_;         // after store_: it writes through it
  ReviewWriter review_writer_;  // after reviews_: writes into it

  // Clouds deferred at Load: the stored point counts of instances whose cloud is not loaded yet
  // (guarded by mutex_), and the loader's state.
  std::map<core::InstanceId, std::size_t> pending_cloud_points_;
  mutable std::mutex clouds_mutex_;
  mutable std::condition_variable clouds_loaded_;
  bool clouds_pending_ = false;  // guarded by clouds_mutex_
  core::Status clouds_status_;   // guarded by clouds_mutex_; the loader's failure
  std::atomic<bool> clouds_stop_{false};
  std::thread cloud_loader_;
};

}  // namespace affordance::engine
