#pragma once
// The change sequences a store object committed itself, kept until its owner takes them
// (KnowledgeStore::TakeOwnCommits): a daemon's follower then skips its own commits instead of
// fetching them back. Only sequences whose commit returned OK are noted; at most kMax are kept
// (the oldest are forgotten: the follower then fetches those, which is only slower).
#include <algorithm>
#include <cstdint>
#include <mutex>
#include <vector>

#include "core/status.h"

namespace affordance::storage {

class OwnCommits {
 public:
  static constexpr std::size_t kMax = 4096;

  // Passes `committed` through; notes `seq` when it is OK.
  core::Status Note(core::Status committed, std::int64_t seq) {
    if (!committed.ok()) return committed;
    std::lock_guard lock(mu_);
    if (seqs_.size() >= kMax) seqs_.erase(seqs_.begin());
    seqs_.push_back(seq);
    return committed;
  }
  // The sequences noted since the last call, ascending.
  std::vector<std::int64_t> Take() {
    std::lock_guard lock(mu_);
    std::vector<std::int64_t> taken;
    taken.swap(seqs_);
    std::sort(taken.begin(), taken.end());
    return taken;
  }

 private:
  std::mutex mu_;
  std::vector<std::int64_t> seqs_;
};

}  // namespace affordance::storage
