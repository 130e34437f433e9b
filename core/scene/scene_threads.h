#pragma once
// Threads of SegmentScene's parallel steps (internal to core/scene): both cores of the 2-core
// machines the daemon serves, as the scene's objects are described (engine/engine_classify.cc).
// Every step gives the same result whatever the number of threads.
#include <cstddef>

#include "core/util/parallel_for.h"

namespace affordance::core::scene_internal {

constexpr int kSceneThreads = 2;

// Runs body(begin, end) over [0, n) cut into contiguous blocks, one per thread; one block below
// min_per_thread items per thread (a thread costs more than it saves).
template <typename Body>
void ForBlocks(std::size_t n, std::size_t min_per_thread, Body&& body) {
  const std::size_t blocks = n < 2 * min_per_thread ? 1 : kSceneThreads;
  ParallelFor(blocks, kSceneThreads,
              [&](std::size_t b) { body(n * b / blocks, n * (b + 1) / blocks); });
}

}  // namespace affordance::core::scene_internal
