#include "core/util/worker_pool.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <system_error>

namespace affordance::core {

// One ParallelFor call: lives on the caller's stack until Run returns, which is after every
// helper that joined it has left (active == 0) and after it left the queue.
struct WorkerPool::Job {
  Call call;
  void* context;
  std::size_t n;
  std::atomic<std::size_t> next{0};  // the next index nobody holds
  std::size_t wanted = 0;            // helpers still to join; mutex_
  std::size_t active = 0;            // helpers inside RunIndices; mutex_
  std::condition_variable done;      // active fell to 0
};

namespace {

std::atomic<WorkerPool*> shared_pool{nullptr};

}  // namespace

WorkerPool::~WorkerPool() { Stop(); }

WorkerPool& WorkerPool::Shared() {
  static WorkerPool* const pool = [] {
    auto* created = new WorkerPool;  // never deleted: see the header
    shared_pool.store(created);
    std::atexit([] { shared_pool.load()->Stop(); });
    pthread_atfork(&WorkerPool::PrepareFork, &WorkerPool::AfterForkInParent,
                   &WorkerPool::AfterForkInChild);
    return created;
  }();
  return *pool;
}

// fork() copies the calling thread only: the mutex must not be held by a helper at that moment,
// and the child's pool has no helpers (queued jobs belong to the parent's other threads).
void WorkerPool::PrepareFork() { shared_pool.load()->mutex_.lock(); }
void WorkerPool::AfterForkInParent() { shared_pool.load()->mutex_.unlock(); }
void WorkerPool::AfterForkInChild() {
  WorkerPool* pool = shared_pool.load();
  pool->forked_ = true;
  pool->queue_.clear();
  pool->mutex_.unlock();
}

void WorkerPool::RunIndices(Job* job) noexcept {
  for (std::size_t i = job->next.fetch_add(1, std::memory_order_relaxed); i < job->n;
       i = job->next.fetch_add(1, std::memory_order_relaxed)) {
    job->call(job->context, i);
  }
}

void WorkerPool::Grow(std::size_t helpers) {
  while (threads_.size() < helpers) {
    try {
      threads_.emplace_back([this] { Work(); });
    } catch (const std::system_error&) {
      break;  // no thread to be had: the callers do the work
    }
  }
}

void WorkerPool::Work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_.wait(lock, [this] { return stopped_ || !queue_.empty(); });
    if (stopped_) return;
    Job* job = queue_.front();
    if (--job->wanted == 0) queue_.pop_front();
    ++job->active;
    lock.unlock();
    RunIndices(job);
    lock.lock();
    // Notified under the mutex: the caller cannot see active == 0, return and destroy the job
    // before this call is done with it.
    if (--job->active == 0) job->done.notify_one();
  }
}

void WorkerPool::Run(std::size_t n, int threads, Call call, void* context) noexcept {
  Job job{call, context, n};
  const std::size_t participants =
      std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, threads)));
  const std::size_t helpers = participants > 0 ? participants - 1 : 0;
  std::size_t asked = 0;
  if (helpers > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stopped_ && !forked_) {
      Grow(helpers);
      asked = std::min(helpers, threads_.size());
      job.wanted = asked;
      if (asked > 0) queue_.push_back(&job);
    }
  }
  for (std::size_t h = 0; h < asked; ++h) work_.notify_one();
  RunIndices(&job);
  if (asked == 0) return;
  std::unique_lock<std::mutex> lock(mutex_);
  if (job.wanted > 0) queue_.erase(std::find(queue_.begin(), queue_.end(), &job));
  job.done.wait(lock, [&job] { return job.active == 0; });
}

void WorkerPool::Stop() {
  std::vector<std::thread> threads;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    if (forked_) return;  // the helpers are the parent's
    threads.swap(threads_);
  }
  work_.notify_all();
  for (std::thread& thread : threads) {
    if (thread.get_id() == std::this_thread::get_id()) {
      thread.detach();  // exit() called from a helper: it cannot join itself
    } else {
      thread.join();
    }
  }
}

std::size_t WorkerPool::helpers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return threads_.size();
}

}  // namespace affordance::core
