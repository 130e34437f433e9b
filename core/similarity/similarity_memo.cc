#include "core/similarity/similarity_memo.h"

namespace affordance::core {

double SimilarityMemo::Get(int kind, const std::shared_ptr<const KdTree>& query,
                           const std::shared_ptr<const KdTree>& instance,
                           const std::function<double()>& score) {
  if (!query || !instance) return score();
  const Key key{kind, query.get(), instance.get()};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(key);
    if (it != entries_.end()) {
      ++hits_;
      return it->second.similarity;
    }
  }
  // Scored outside the lock: two threads may score one pair at once, to the same value.
  const double similarity = score();
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.emplace(key, Entry{query, instance, similarity});
  return similarity;
}

std::size_t SimilarityMemo::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

std::size_t SimilarityMemo::hits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hits_;
}

}  // namespace affordance::core
