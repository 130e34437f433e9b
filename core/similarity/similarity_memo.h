#pragma once
// Memo of pair similarities for callers that score the same (query, instance) pairs many times
// over, such as a cross-validation whose folds, open-set probes and learner rows all align the
// same clouds (core/eval). A pair is told by the kd-trees of its two representations
// (Representation::tree, built once over the cloud and shared by every copy of it), so a hit is
// the very representation pair that was scored: answers are those of scoring it again, since
// every similarity is a pure function of the two representations and the configuration.
//
// Contract: one memo serves one SimilarityConfig (apart from the memo itself), and the
// representations keep their clouds and primitives unchanged while it lives. The memo holds the
// trees it has seen, so a tree's address is never reused for another cloud. Thread-safe.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "core/search/kdtree.h"

namespace affordance::core {

class SimilarityMemo {
 public:
  // The similarity of the pair of kind `kind` (an enum value), computing it with `score` the
  // first time. A pair without both trees is not memoised (scored every time).
  double Get(int kind, const std::shared_ptr<const KdTree>& query,
             const std::shared_ptr<const KdTree>& instance, const std::function<double()>& score);

  std::size_t size() const;
  std::size_t hits() const;

 private:
  using Key = std::tuple<int, const KdTree*, const KdTree*>;
  struct Entry {
    std::shared_ptr<const KdTree> query, instance;  // held: their addresses stay theirs
    double similarity;
  };
  mutable std::mutex mutex_;
  std::map<Key, Entry> entries_;
  std::size_t hits_ = 0;
};

}  // namespace affordance::core
