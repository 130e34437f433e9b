// KnowledgeEngine: following a store other daemons write too (the fleet), and the store's
// reachability.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <mutex>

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
    std::shared_lock lock(mutex_);
    seq = applied_seq_;
  }
  // Fetched (and the clouds decoded) without the exclusive lock: classification goes on.
  AFF_ASSIGN_OR_RETURN(storage::ChangeBatch batch, store_->ChangesSince(seq));
  if (batch.latest_seq <= seq) return core::Status::Ok();
  AFF_ASSIGN_OR_RETURN(const storage::LearnerState state, store_->LoadLearnerState());
  std::unique_lock lock(mutex_);
  if (!store_) return core::Unavailable("the daemon is shutting down");
  ApplyChangesLocked(std::move(batch), state);
  return core::Status::Ok();
}

void KnowledgeEngine::ApplyChangesLocked(storage::ChangeBatch batch,
                                         const storage::LearnerState& state) {
  if (batch.latest_seq <= applied_seq_) return;  // applied meanwhile
  std::vector<core::InstanceId> added, removed;
  for (core::InstanceId id : batch.removed) {
    if (!learner_.Remove(id)) continue;
    metadata_.erase(id);
    removed.push_back(id);
  }
  for (storage::StoredInstance& stored : batch.added) {
    const core::InstanceId id = stored.instance.id;
    if (learner_.Contains(id)) continue;  // this engine's own commit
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
