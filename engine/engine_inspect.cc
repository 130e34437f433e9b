// KnowledgeEngine: listing and reading instances.
#include <algorithm>
#include <mutex>

#include "engine/knowledge_engine.h"

namespace affordance::engine {

InstanceEntry KnowledgeEngine::EntryLocked(
    const std::shared_ptr<const core::Instance>& instance) const {
  InstanceEntry entry;
  entry.instance = instance;
  const auto meta = metadata_.find(instance->id);
  if (meta != metadata_.end()) entry.metadata = meta->second;
  entry.record = learner_.RecordOf(instance->id);
  const auto pending = pending_cloud_points_.find(instance->id);
  entry.cloud_points = pending != pending_cloud_points_.end()
                           ? pending->second
                           : instance->representation.cloud.size();
  return entry;
}

core::StatusOr<InstancePage> KnowledgeEngine::List(const ListRequest& request) const {
  AFF_RETURN_IF_ERROR(CheckServing());
  if (request.page_size < 0) return core::InvalidArgument("page_size must be >= 0");
  const int page_size = request.page_size == 0 ? 100 : std::min(request.page_size, 1000);
  core::InstanceId after = 0;
  if (!request.page_token.empty()) {
    try {
      std::size_t used = 0;
      after = std::stoll(request.page_token, &used);
      if (used != request.page_token.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      return core::InvalidArgument("malformed page_token");
    }
  }
  std::shared_lock lock(mutex_);
  std::vector<std::shared_ptr<const core::Instance>> matching;
  for (const auto& instance : learner_.instances()) {
    const auto& labels = instance->labels;
    if (!request.label.empty() &&
        std::find(labels.begin(), labels.end(), request.label) == labels.end()) {
      continue;
    }
    matching.push_back(instance);
  }
  std::sort(matching.begin(), matching.end(),
            [](const auto& a, const auto& b) { return a->id < b->id; });
  InstancePage page;
  page.total = static_cast<std::int64_t>(matching.size());
  auto it = std::upper_bound(matching.begin(), matching.end(), after,
                             [](core::InstanceId id, const auto& i) { return id < i->id; });
  for (int n = 0; it != matching.end() && n < page_size; ++it, ++n) {
    page.entries.push_back(EntryLocked(*it));
  }
  if (it != matching.end()) page.next_page_token = std::to_string((*(it - 1))->id);
  return page;
}

core::StatusOr<InstanceEntry> KnowledgeEngine::Get(core::InstanceId id) const {
  AFF_RETURN_IF_ERROR(CheckServing());
  std::shared_lock lock(mutex_);
  auto instance = learner_.Find(id);
  if (!instance) return core::NotFound("no instance with id " + std::to_string(id));
  if (pending_cloud_points_.count(id) == 0) return EntryLocked(instance);
  // Its cloud is not loaded yet: the whole instance from the store.
  AFF_ASSIGN_OR_RETURN(std::optional<storage::StoredInstance> stored, store_->Get(id));
  if (!stored) return core::NotFound("no instance with id " + std::to_string(id));
  return EntryLocked(std::make_shared<const core::Instance>(std::move(stored->instance)));
}

core::StatusOr<std::string> KnowledgeEngine::TaughtCloud(core::InstanceId id) const {
  AFF_RETURN_IF_ERROR(CheckServing());
  std::shared_lock lock(mutex_);
  if (!learner_.Contains(id)) return core::NotFound("no instance with id " + std::to_string(id));
  if (!store_) return core::Unavailable("the daemon is shutting down");
  auto kept = store_->GetTaughtCloud(id);
  AFF_RETURN_IF_ERROR(NoteStore(kept.status()));
  if (!kept->has_value()) {
    return core::NotFound("instance " + std::to_string(id) +
                          " has no taught cloud kept (taught before the daemon kept them); export "
                          "its stored cloud instead (without --as-taught)");
  }
  return std::move(**kept);
}

}  // namespace affordance::engine
