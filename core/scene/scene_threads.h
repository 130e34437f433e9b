#pragma once
// Threads of SegmentScene's parallel steps (internal to core/scene): both cores of the 2-core
// machines the daemon serves, as the scene's objects are described (engine/engine_classify.cc).
// Every step gives the same result whatever the number of threads.
#include <algorithm>
#include <cstddef>

#include "core/util/parallel_for.h"

namespace affordance::core::scene_internal {

constexpr int kSceneThreads = 2;

// Runs body(begin, end) over [0, n) cut into contiguous chunks of at least min_per_thread items
// (a thread costs more than fewer save), at most kChunks, handed out to kSceneThreads threads as
// they come free: on a busy machine a late thread leaves its share to the other.
constexpr std::size_t kChunks = 8;
template <typename Body>
void ForBlocks(std::size_t n, std::size_t min_per_thread, Body&& body) {
  const std::size_t chunks =
      std::clamp<std::size_t>(n / std::max<std::size_t>(min_per_thread, 1), 1, kChunks);
  ParallelFor(chunks, kSceneThreads,
              [&](std::size_t c) { body(n * c / chunks, n * (c + 1) / chunks); });
}

}  // namespace affordance::core::scene_internal
