#pragma once
// Runs body(i) for i in [0, n) on up to `threads` threads (the caller's included). Indices are
// handed out dynamically, so uneven work balances. body must be safe to call concurrently and
// must not throw. The helpers are the long-lived threads of WorkerPool::Shared()
// (core/util/worker_pool.h: no thread is started per call, concurrent and nested calls are safe,
// and a busy helper leaves its share to the caller).
#include <cstddef>
#include <memory>
#include <type_traits>

#include "core/util/worker_pool.h"

namespace affordance::core {

template <typename Body>
void ParallelFor(std::size_t n, int threads, Body&& body) {
  if (n <= 1 || threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  using BodyType = std::remove_reference_t<Body>;
  WorkerPool::Shared().Run(
      n, threads, [](void* context, std::size_t i) { (*static_cast<BodyType*>(context))(i); },
      const_cast<void*>(static_cast<const void*>(std::addressof(body))));
}

}  // namespace affordance::core
