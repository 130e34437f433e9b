#pragma once
// Long-lived helper threads for ParallelFor (core/util/parallel_for.h), so that a parallel step
// costs a wake-up instead of a thread start and a join (SegmentScene runs about 15 such steps per
// frame; docs/SPEED.md, "A pool for the scene's parallel steps").
//
// Contract of Run(n, threads, call, context): call(context, i) runs exactly once for every i in
// [0, n), on the calling thread and on up to threads - 1 helpers, and Run returns after the last
// of them; everything the calls wrote is then visible to the caller. Indices are handed out one
// by one as threads come free, so which thread runs an index never changes a result that does
// not depend on it. The caller never waits for a helper to arrive: it runs every index no helper
// has taken, and a helper that comes late finds nothing left (on a busy machine the caller does
// it all, as with threads = 1). So Run cannot deadlock, whatever the number of callers at once,
// nested calls (a call that runs Run) included: a thread waits only for helpers that are running
// its own indices. call must not throw (an exception ends the process, as it did with a
// std::thread per helper).
//
// Threads: the pool grows to the largest threads - 1 one call has asked for, never beyond, and
// concurrent callers share those helpers (with 16 requests at once the daemon runs 16 callers and
// one helper, not 16 callers and 16 helpers).
#include <pthread.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace affordance::core {

class WorkerPool {
 public:
  using Call = void (*)(void* context, std::size_t index);

  WorkerPool() = default;
  // Stops and joins the helpers (Stop()).
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // The process's pool, used by ParallelFor. It is never destroyed: at exit its helpers are
  // stopped and joined (std::atexit), and a Run after that runs on the caller alone. In a child
  // of fork() (which copies the calling thread only) it has no helpers and runs on the caller.
  static WorkerPool& Shared();

  void Run(std::size_t n, int threads, Call call, void* context) noexcept;

  // Helpers finish the indices they hold and exit; later Runs use the caller alone. Idempotent.
  void Stop();

  // Helper threads the pool holds (0 after Stop).
  std::size_t helpers() const;

 private:
  struct Job;
  static void RunIndices(Job* job) noexcept;
  void Grow(std::size_t helpers);  // mutex_ held
  void Work();
  static void PrepareFork();
  static void AfterForkInParent();
  static void AfterForkInChild();

  mutable std::mutex mutex_;
  std::condition_variable work_;  // a job was queued, or Stop
  std::deque<Job*> queue_;        // jobs that still want helpers, oldest first
  std::vector<std::thread> threads_;
  bool stopped_ = false;
  bool forked_ = false;  // in a fork() child: the helpers are not there
};

}  // namespace affordance::core
