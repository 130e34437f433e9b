#pragma once
// The review queue: the most recent uncertain answers (answered `unknown`, or a calibrated
// confidence below review.confidence_below), kept with the object as it was described so that an
// operator can label it later (active learning: ask about what the knowledge base does not know).
//
// Bounded by review.max_entries and review.max_bytes (the oldest goes first) and persisted in the
// knowledge base store, under store markers: "review/index" lists the kept ids, "review/<id>" holds
// one item (a text header, then the cloud as binary_compressed PCD). Both backends keep markers,
// so no schema change is needed. In a fleet every daemon keeps its own queue in memory and writes
// the shared index: a daemon sees other daemons' items after its next start, and two daemons
// adding at the same moment may each drop the other's newest item from the index (the item
// itself stays in the store until overwritten). Thread-safe.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "config/daemon_config.h"
#include "core/cloud.h"
#include "core/learning/learner.h"
#include "core/status.h"
#include "storage/knowledge_store.h"

namespace affordance::engine {

struct ReviewSummary {
  std::int64_t id = 0;
  std::int64_t created_unix_ms = 0;
  std::string answer;         // the label answered, "unknown" when rejected
  std::string nearest_label;  // the label set the learner would have answered
  double confidence = 0;
  std::vector<core::LabelScore> guesses;  // best first
  std::string origin;                     // "classify", or "scene object N"
  std::size_t points = 0;
  std::size_t bytes = 0;  // encoded size, counted against review.max_bytes
};

struct ReviewItem {
  ReviewSummary summary;
  core::Cloud cloud;  // the object as described (isolated and voxelised)
};

class ReviewQueue {
 public:
  ReviewQueue(server::ReviewConfig config, storage::KnowledgeStore* store);

  // Reads the kept items from the store; an item that cannot be decoded is dropped (and named in
  // the returned warning, empty when none was).
  core::StatusOr<std::string> Load();
  // True when `answer` should be kept for review.
  bool Uncertain(const core::OpenSetAnswer& answer) const;
  // Keeps the item under a new id (returned), evicting the oldest beyond the bounds; the store
  // write is durable when it returns OK. ResourceExhausted when the item alone exceeds max_bytes.
  core::StatusOr<std::int64_t> Add(ReviewItem item);
  std::vector<ReviewSummary> List() const;  // oldest first
  core::StatusOr<ReviewItem> Get(std::int64_t id) const;
  core::Status Remove(std::int64_t id);  // NotFound when not kept
  std::size_t bytes() const;
  // Forgets the store (it is being closed): later calls that need it are Unavailable.
  void Detach();

 private:
  core::Status CheckAttachedLocked() const;
  core::Status WriteIndexLocked();
  core::Status EvictLocked(std::size_t incoming_bytes);

  const server::ReviewConfig config_;
  mutable std::mutex mutex_;
  storage::KnowledgeStore* store_;               // guarded; not owned, null once detached
  std::map<std::int64_t, ReviewSummary> items_;  // guarded; by id = by age
  std::int64_t next_id_ = 1;                     // guarded
  std::size_t bytes_ = 0;                        // guarded
};

// The marker value of one item and its inverse (exposed for tests).
std::string EncodeReviewItem(const ReviewItem& item);
core::StatusOr<ReviewItem> DecodeReviewItem(const std::string& bytes);

}  // namespace affordance::engine
