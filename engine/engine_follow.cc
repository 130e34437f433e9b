// KnowledgeEngine: following a store other daemons write too (the fleet), and the store's
// reachability.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <mutex>
#include <set>

#include "engine/calibration_state.h"
#include "engine/knowledge_engine.h"

namespace affordance::engine {

core::Status KnowledgeEngine::NoteStore(core::Status status) const {
  const bool unreachable = status.code() == core::StatusCode::kUnavailable;
  std::lock_guard lock(store_health_mutex_);
  if (unreachable && store_health_.ok()) {
    spdlog::warn("knowledge base store unreachable: {}", status.message());
  } else if (!unreachable && !store_health_.ok()) {
    spdlog::info("knowledge base store reachable again");
  }
  store_health_ = unreachable ? status : core::Status::Ok();
  return status;
}

core::Status KnowledgeEngine::StoreHealth() const {
  std::lock_guard lock(store_health_mutex_);
  return store_health_;
}

core::Status KnowledgeEngine::CheckStoreReachable() const {
  // Without a follower nothing would notice the store coming back: each write tries it.
  if (!following_) return core::Status::Ok();
  const core::Status health = StoreHealth();
  if (health.ok()) return health;
  return core::Unavailable(
      "the knowledge base store cannot be reached, so nothing can be made durable; answers "
      "still come from memory. Retry when it is back (" +
      health.message() + ")");
}

void KnowledgeEngine::StartFollowing(std::chrono::milliseconds wait) {
  follow_stop_ = false;
  following_ = true;
  follower_ = std::thread([this, wait] { FollowLoop(wait); });
}

void KnowledgeEngine::FollowLoop(std::chrono::milliseconds wait) {
  constexpr int kMinBackoffMs = 100, kMaxBackoffMs = 5000;
  int backoff_ms = kMinBackoffMs;
  while (!follow_stop_) {
    std::int64_t seq = 0;
    {
      std::shared_lock lock(mutex_);
      seq = applied_seq_;
    }
    auto changed = store_->WaitForChange(seq, static_cast<int>(wait.count()));
    core::Status status = changed.ok() && *changed ? CatchUp() : changed.status();
    if (NoteStore(status).ok()) {
      backoff_ms = kMinBackoffMs;
      continue;
    }
    if (status.code() != core::StatusCode::kUnavailable) {
      spdlog::error("following the knowledge base store: {}", status.ToString());
    }
    // Reconnection with backoff; the next successful round catches up on everything missed.
    for (int slept = 0; slept < backoff_ms && !follow_stop_; slept += 50) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    backoff_ms = std::min(2 * backoff_ms, kMaxBackoffMs);
  }
}

core::Status KnowledgeEngine::CatchUp() {
  std::int64_t seq = 0;
  {
    // Own commits made outside the engine's writes (the review queue's markers) are skipped
    // here, before anything is fetched.
    std::unique_lock lock(mutex_);
    if (!store_) return core::Unavailable("the daemon is shutting down");
    SkipOwnCommitsLocked();
    seq = applied_seq_;
  }
  // Fetched (and the clouds decoded) without the exclusive lock: classification goes on.
  AFF_ASSIGN_OR_RETURN(storage::ChangeBatch batch, store_->ChangesSince(seq));
  if (batch.latest_seq <= seq) return core::Status::Ok();
  if (batch.reload) {
    AFF_ASSIGN_OR_RETURN(batch, ReloadBatch(batch.latest_seq));
  }
  AFF_ASSIGN_OR_RETURN(const storage::LearnerState state, store_->LoadLearnerState());
  std::unique_lock lock(mutex_);
  if (!store_) return core::Unavailable("the daemon is shutting down");
  ApplyChangesLocked(std::move(batch), state);
  SkipOwnCommitsLocked();
  return core::Status::Ok();
}

core::StatusOr<storage::ChangeBatch> KnowledgeEngine::ReloadBatch(std::int64_t latest_seq) {
  spdlog::warn(
      "this daemon fell behind the store's change feed (its older rows were pruned): reloading "
      "the whole knowledge base");
  AFF_ASSIGN_OR_RETURN(std::vector<storage::StoredInstance> stored, store_->LoadAll());
  storage::ChangeBatch batch;
  batch.latest_seq = latest_seq;
  std::set<core::InstanceId> stored_ids;
  std::shared_lock lock(mutex_);
  for (storage::StoredInstance& s : stored) {
    stored_ids.insert(s.instance.id);
    if (learner_.Contains(s.instance.id)) {
      batch.record_updates.emplace_back(s.instance.id, s.instance.record);
    } else {
      batch.added.push_back(std::move(s));
    }
  }
  for (const auto& instance : learner_.instances()) {
    if (stored_ids.count(instance->id) == 0) batch.removed.push_back(instance->id);
  }
  return batch;
}

void KnowledgeEngine::SkipOwnCommitsLocked() {
  const std::vector<std::int64_t> taken = store_->TakeOwnCommits();
  own_commits_.insert(taken.begin(), taken.end());
  // The writers bound the change feed: every kPruneEvery commits, the rows beyond the store's
  // window go (a failure only leaves the table longer).
  constexpr std::size_t kPruneEvery = 64;
  commits_since_prune_ += taken.size();
  if (commits_since_prune_ >= kPruneEvery) {
    commits_since_prune_ = 0;
    const auto pruned = store_->PruneChanges();
    if (!pruned.ok()) spdlog::warn("pruning the change feed: {}", pruned.status().ToString());
  }
  while (!own_commits_.empty() && *own_commits_.begin() <= applied_seq_ + 1) {
    applied_seq_ = std::max(applied_seq_, *own_commits_.begin());
    own_commits_.erase(own_commits_.begin());
  }
}

std::uint64_t KnowledgeEngine::FollowedBatches() const {
  std::shared_lock lock(mutex_);
  return followed_batches_;
}

void KnowledgeEngine::ApplyChangesLocked(storage::ChangeBatch batch,
                                         const storage::LearnerState& state) {
  if (batch.latest_seq <= applied_seq_) return;  // applied meanwhile
  ++followed_batches_;
  std::vector<core::InstanceId> added, removed;
  for (core::InstanceId id : batch.removed) {
    if (!learner_.Remove(id)) continue;
    metadata_.erase(id);
    removed.push_back(id);
  }
  for (storage::StoredInstance& stored : batch.added) {
    const core::InstanceId id = stored.instance.id;
    if (learner_.Contains(id)) continue;  // this engine's own commit
    calibration_.SetGroup(id, ProvenanceGroup(stored.metadata));
    metadata_[id] = std::move(stored.metadata);
    learner_.Add(std::move(stored.instance));
    added.push_back(id);
  }
  for (const auto& [id, record] : batch.record_updates) learner_.UpdateRecord(id, record);
  learner_.RestoreState(state.class_counts, state.taught);
  applied_seq_ = batch.latest_seq;
  if (added.empty() && removed.empty()) return;
  // The calibration follows in memory; the daemon that committed saved it.
  calibration_.Update(learner_, added, removed);
  ++generation_;
  spdlog::info("followed the knowledge base store to change {}: {} added, {} removed", applied_seq_,
               added.size(), removed.size());
}

}  // namespace affordance::engine
