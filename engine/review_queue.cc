#include "engine/review_queue.h"

#include <sstream>

#include "core/io/cloud_reader.h"
#include "core/io/pcd_writer.h"
#include "core/learning/open_set.h"

namespace affordance::engine {
namespace {

constexpr const char kIndexKey[] = "review/index";

std::string ItemKey(std::int64_t id) { return "review/" + std::to_string(id); }

}  // namespace

// Header lines "key value" (labels last on their line: they hold no newline), a blank line, then
// the PCD bytes.
std::string EncodeReviewItem(const ReviewItem& item) {
  const ReviewSummary& s = item.summary;
  std::ostringstream out;
  out.precision(17);
  out << "affordance-review 1\n"
      << "id " << s.id << "\ncreated_unix_ms " << s.created_unix_ms << "\nconfidence "
      << s.confidence << "\norigin " << s.origin << "\nanswer " << s.answer << "\nnearest "
      << s.nearest_label << "\n";
  for (const core::LabelScore& g : s.guesses) out << "guess " << g.score << " " << g.label << "\n";
  out << "\n" << core::WritePcd(item.cloud, core::PcdEncoding::kBinaryCompressed);
  return out.str();
}

core::StatusOr<ReviewItem> DecodeReviewItem(const std::string& bytes) {
  const std::size_t end = bytes.find("\n\n");
  if (bytes.rfind("affordance-review 1\n", 0) != 0 || end == std::string::npos)
    return core::DataLoss("not a review item");
  ReviewItem item;
  ReviewSummary& s = item.summary;
  std::istringstream header(bytes.substr(0, end + 1));
  std::string line;
  std::getline(header, line);
  while (std::getline(header, line)) {
    const std::size_t space = line.find(' ');
    const std::string key = line.substr(0, space);
    const std::string value = space == std::string::npos ? "" : line.substr(space + 1);
    try {
      if (key == "id") s.id = std::stoll(value);
      if (key == "created_unix_ms") s.created_unix_ms = std::stoll(value);
      if (key == "confidence") s.confidence = std::stod(value);
      if (key == "origin") s.origin = value;
      if (key == "answer") s.answer = value;
      if (key == "nearest") s.nearest_label = value;
      if (key == "guess") {
        const std::size_t split = value.find(' ');
        s.guesses.push_back({value.substr(split == std::string::npos ? value.size() : split + 1),
                             std::stod(value.substr(0, split))});
      }
    } catch (const std::exception&) {
      return core::DataLoss("review item: bad '" + key + "' line");
    }
  }
  AFF_ASSIGN_OR_RETURN(item.cloud, core::ReadPcd(std::string_view(bytes).substr(end + 2)));
  if (s.id <= 0) return core::DataLoss("review item without an id");
  s.points = item.cloud.size();
  s.bytes = bytes.size();
  return item;
}

ReviewQueue::ReviewQueue(server::ReviewConfig config, storage::KnowledgeStore* store)
    : config_(config), store_(store) {}

core::Status ReviewQueue::CheckAttachedLocked() const {
  return store_ != nullptr ? core::Status::Ok() : core::Unavailable("the store is closed");
}

void ReviewQueue::Detach() {
  std::lock_guard lock(mutex_);
  store_ = nullptr;
}

core::StatusOr<std::string> ReviewQueue::Load() {
  std::lock_guard lock(mutex_);
  AFF_RETURN_IF_ERROR(CheckAttachedLocked());
  items_.clear();
  bytes_ = 0;
  AFF_ASSIGN_OR_RETURN(const std::string index, store_->GetMarker(kIndexKey));
  std::istringstream in(index);
  std::string warning;
  if (!(in >> next_id_)) next_id_ = 1;
  for (std::int64_t id = 0; in >> id;) {
    AFF_ASSIGN_OR_RETURN(const std::string bytes, store_->GetMarker(ItemKey(id)));
    auto item = DecodeReviewItem(bytes);
    if (!item.ok() || item->summary.id != id) {
      warning += (warning.empty() ? "" : "; ") + ItemKey(id) + ": " +
                 (item.ok() ? "id mismatch" : item.status().message());
      continue;
    }
    bytes_ += item->summary.bytes;
    next_id_ = std::max(next_id_, id + 1);
    items_[id] = std::move(item->summary);
  }
  if (!warning.empty()) AFF_RETURN_IF_ERROR(WriteIndexLocked());
  return warning;
}

bool ReviewQueue::Uncertain(const core::OpenSetAnswer& answer) const {
  return config_.enabled && (answer.rejected || answer.confidence < config_.confidence_below);
}

core::StatusOr<std::int64_t> ReviewQueue::Add(ReviewItem item) {
  std::lock_guard lock(mutex_);
  AFF_RETURN_IF_ERROR(CheckAttachedLocked());
  item.summary.id = next_id_;
  item.summary.points = item.cloud.size();
  std::string encoded = EncodeReviewItem(item);
  item.summary.bytes = encoded.size();
  if (encoded.size() > config_.max_bytes)
    return core::ResourceExhausted("a review item of " + std::to_string(encoded.size()) +
                                   " bytes exceeds review.max_bytes");
  AFF_RETURN_IF_ERROR(EvictLocked(encoded.size()));
  AFF_RETURN_IF_ERROR(store_->SetMarker(ItemKey(item.summary.id), encoded));
  ++next_id_;
  bytes_ += encoded.size();
  const std::int64_t id = item.summary.id;
  items_[id] = std::move(item.summary);
  AFF_RETURN_IF_ERROR(WriteIndexLocked());
  return id;
}

core::Status ReviewQueue::EvictLocked(std::size_t incoming_bytes) {
  while (!items_.empty() && (static_cast<int>(items_.size()) + 1 > config_.max_entries ||
                             bytes_ + incoming_bytes > config_.max_bytes)) {
    const auto oldest = items_.begin();
    AFF_RETURN_IF_ERROR(store_->SetMarker(ItemKey(oldest->first), ""));
    bytes_ -= oldest->second.bytes;
    items_.erase(oldest);
  }
  return core::Status::Ok();
}

// "next_id id id ...": written after the items it names, so a crash between the two leaves an
// item the index does not name (overwritten later), never an index naming a missing item.
core::Status ReviewQueue::WriteIndexLocked() {
  std::string index = std::to_string(next_id_);
  for (const auto& [id, summary] : items_) index += " " + std::to_string(id);
  return store_->SetMarker(kIndexKey, index);
}

std::vector<ReviewSummary> ReviewQueue::List() const {
  std::lock_guard lock(mutex_);
  std::vector<ReviewSummary> out;
  for (const auto& [id, summary] : items_) out.push_back(summary);
  return out;
}

core::StatusOr<ReviewItem> ReviewQueue::Get(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  if (!items_.count(id)) return core::NotFound("no review item " + std::to_string(id));
  AFF_RETURN_IF_ERROR(CheckAttachedLocked());
  AFF_ASSIGN_OR_RETURN(const std::string bytes, store_->GetMarker(ItemKey(id)));
  return DecodeReviewItem(bytes);
}

core::Status ReviewQueue::Remove(std::int64_t id) {
  std::lock_guard lock(mutex_);
  const auto it = items_.find(id);
  if (it == items_.end()) return core::NotFound("no review item " + std::to_string(id));
  AFF_RETURN_IF_ERROR(CheckAttachedLocked());
  const std::size_t item_bytes = it->second.bytes;
  items_.erase(it);
  bytes_ -= item_bytes;
  AFF_RETURN_IF_ERROR(WriteIndexLocked());
  return store_->SetMarker(ItemKey(id), "");
}

std::size_t ReviewQueue::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

}  // namespace affordance::engine
