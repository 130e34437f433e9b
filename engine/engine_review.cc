// KnowledgeEngine: the review queue (engine/review_queue.h) -- uncertain answers kept for an
// operator, and teaching or dropping them.
#include <spdlog/spdlog.h>

#include <chrono>

#include "core/io/pcd_writer.h"
#include "engine/knowledge_engine.h"
#include "engine/sha256.h"

namespace affordance::engine {
namespace {

constexpr std::size_t kGuessesKept = 5;

std::int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void KnowledgeEngine::LoadReviews() {
  auto warning = reviews_.Load();
  if (!warning.ok()) {
    spdlog::warn("review queue not loaded, it starts empty: {}", warning.status().message());
  } else if (!warning->empty()) {
    spdlog::warn("review queue: dropped items that could not be read: {}", *warning);
  }
}

void KnowledgeEngine::OfferForReview(const core::Points& object,
                                     const core::Classification& classification,
                                     std::string origin) {
  if (!classification.open_set || !reviews_.Uncertain(*classification.open_set)) return;
  if (!CheckStoreReachable().ok()) return;  // degraded: answer without waiting on the store
  ReviewItem item;
  ReviewSummary& s = item.summary;
  s.created_unix_ms = NowUnixMs();
  s.answer = classification.open_set->label;
  s.nearest_label = classification.open_set->nearest_label;
  s.confidence = classification.open_set->confidence;
  s.origin = std::move(origin);
  for (std::size_t i = 0; i < classification.labels.size() && i < kGuessesKept; ++i)
    s.guesses.push_back(classification.labels[i]);
  item.cloud.points = object;
  item.cloud.width = static_cast<std::uint32_t>(object.size());
  if (!review_writer_.Offer(std::move(item)))
    spdlog::warn("review queue: an uncertain answer was not kept ({} writes already waiting)",
                 config_.review.max_entries);
}

core::StatusOr<std::vector<ReviewSummary>> KnowledgeEngine::ListReviews() const {
  AFF_RETURN_IF_ERROR(CheckServing());
  review_writer_.WaitForPending();
  return reviews_.List();
}

core::StatusOr<ReviewItem> KnowledgeEngine::GetReview(std::int64_t id) const {
  AFF_RETURN_IF_ERROR(CheckServing());
  review_writer_.WaitForPending();
  return reviews_.Get(id);
}

core::StatusOr<TeachResult> KnowledgeEngine::TeachReview(std::int64_t id,
                                                         std::vector<std::string> labels,
                                                         const core::CancelFn& cancelled) {
  AFF_ASSIGN_OR_RETURN(ReviewItem item, GetReview(id));
  const ReviewSummary& s = item.summary;
  TeachInput input;
  input.labels = std::move(labels);
  input.metadata.name = "review " + std::to_string(id);
  input.metadata.source = "review:" + std::to_string(id) + " (" + s.origin + ")";
  input.metadata.note = "asked at unix ms " + std::to_string(s.created_unix_ms) + ", answered " +
                        s.answer + " (nearest " + s.nearest_label + ", confidence " +
                        std::to_string(s.confidence) + ")";
  input.metadata.content_sha256 =
      Sha256Hex(core::WritePcd(item.cloud, core::PcdEncoding::kBinaryCompressed));
  input.cloud = std::move(item.cloud);
  AFF_ASSIGN_OR_RETURN(TeachResult taught, Teach(std::move(input), cancelled));
  // Only once the Teach is durable: a failure before leaves the item to be taught again.
  AFF_RETURN_IF_ERROR(reviews_.Remove(id));
  return taught;
}

core::Status KnowledgeEngine::DropReview(std::int64_t id) {
  AFF_RETURN_IF_ERROR(CheckServing());
  AFF_RETURN_IF_ERROR(CheckStoreReachable());
  review_writer_.WaitForPending();
  return reviews_.Remove(id);
}

}  // namespace affordance::engine
