// core/util/parallel_for.h and core/util/worker_pool.h against the serial loop: every index runs
// exactly once and the results equal the serial ones for any thread count; concurrent callers
// (the daemon's 16 requests) and nested calls finish and share one helper; a busy helper never
// holds a caller up; Stop while callers run loses no index; a fork() child runs on its caller.
// Under ThreadSanitizer (docs/SPEED.md gives the command) the plain writes of the bodies, read by
// the caller after each call, are the check that a call's writes are published to its caller.
#include "core/util/worker_pool.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <numeric>
#include <set>
#include <thread>
#include <vector>

#include "core/util/parallel_for.h"

namespace affordance::core {
namespace {

std::uint64_t Work(std::size_t i) { return (i * 2654435761u) ^ (i >> 3); }

std::vector<std::uint64_t> Serial(std::size_t n) {
  std::vector<std::uint64_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = Work(i);
  return out;
}

TEST(ParallelFor, EveryIndexRunsOnceAndTheResultIsTheSerialOneForAnyThreadCount) {
  for (const std::size_t n : {0, 1, 2, 7, 1000}) {
    for (const int threads : {-1, 0, 1, 2, 3, 8, 64}) {
      std::vector<std::uint64_t> out(n, 0);
      std::vector<std::atomic<int>> runs(n);
      ParallelFor(n, threads, [&](std::size_t i) {
        runs[i].fetch_add(1);
        out[i] = Work(i);
      });
      EXPECT_EQ(out, Serial(n)) << n << " indices, " << threads << " threads";
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "index " << i;
    }
  }
}

TEST(ParallelFor, NoMoreThreadsThanAskedRunTheBodies) {
  const std::size_t before = WorkerPool::Shared().helpers();  // 0 when ctest runs this test alone
  for (const int threads : {1, 2, 3, 5}) {
    for (int repeat = 0; repeat < 20; ++repeat) {
      std::mutex mutex;
      std::set<std::thread::id> seen;
      ParallelFor(64, threads, [&](std::size_t) {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        std::lock_guard<std::mutex> lock(mutex);
        seen.insert(std::this_thread::get_id());
      });
      ASSERT_LE(seen.size(), static_cast<std::size_t>(threads));
    }
  }
  // The largest threads - 1 asked, never more.
  EXPECT_EQ(WorkerPool::Shared().helpers(), std::max<std::size_t>(before, 4));
}

// The daemon's case: 16 requests at once, each running 2-thread steps, some of them nested (the
// scene's objects described in parallel, each description parallel again). All finish, answer
// as the serial loop does, and share one helper thread.
TEST(ParallelFor, SixteenConcurrentCallersWithNestedCallsFinishAndShareOneHelper) {
  constexpr int kCallers = 16;
  constexpr std::size_t kOuter = 8, kInner = 50;
  std::vector<std::uint64_t> expected(kOuter, 0);
  for (std::size_t o = 0; o < kOuter; ++o)
    for (std::size_t i = 0; i < kInner; ++i) expected[o] += Work(o * kInner + i);
  const std::size_t before = WorkerPool::Shared().helpers();
  std::atomic<int> wrong{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < kCallers; ++c) {
    callers.emplace_back([&] {
      for (int round = 0; round < 30; ++round) {
        std::vector<std::uint64_t> sums(kOuter, 0);
        ParallelFor(kOuter, 2, [&](std::size_t o) {
          std::vector<std::uint64_t> parts(kInner);
          ParallelFor(kInner, 2, [&](std::size_t i) { parts[i] = Work(o * kInner + i); });
          sums[o] = std::accumulate(parts.begin(), parts.end(), std::uint64_t{0});
        });
        if (sums != expected) wrong.fetch_add(1);
      }
    });
  }
  for (std::thread& caller : callers) caller.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(WorkerPool::Shared().helpers(), std::max<std::size_t>(before, 1));
}

// The caller never waits for a helper to arrive: with the only helper held by another call, a
// second call still completes, every index on its caller.
TEST(WorkerPool, ABusyHelperLeavesItsShareToTheCaller) {
  WorkerPool pool;
  struct Holding {
    std::atomic<bool> helper_inside{false}, release{false};
    std::atomic<int> runs{0};
    std::thread::id owner;
  } holding;
  // Two indices: the owner's waits until the helper holds the other, which waits for release.
  std::thread holder([&] {
    holding.owner = std::this_thread::get_id();
    pool.Run(
        2, 2,
        [](void* context, std::size_t) {
          auto* h = static_cast<Holding*>(context);
          h->runs.fetch_add(1);
          const bool helper = std::this_thread::get_id() != h->owner;
          if (helper) h->helper_inside.store(true);
          std::atomic<bool>& until = helper ? h->release : h->helper_inside;
          const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
          while (!until.load() && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        },
        &holding);
  });
  while (!holding.helper_inside.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::vector<std::uint64_t> out(100, 0);
  struct Fill {
    std::vector<std::uint64_t>* out;
  } fill{&out};
  pool.Run(
      out.size(), 2,
      [](void* context, std::size_t i) { (*static_cast<Fill*>(context)->out)[i] = Work(i); },
      &fill);
  EXPECT_EQ(out, Serial(out.size()));
  EXPECT_FALSE(holding.release.load());  // done while the helper was still held
  holding.release.store(true);
  holder.join();
  EXPECT_EQ(holding.runs.load(), 2);
  EXPECT_EQ(pool.helpers(), 1u);
}

// Stop (at exit, or a pool's destructor) while callers run: every call still runs every index,
// later calls run on their callers, and the helpers are joined.
TEST(WorkerPool, StopWhileCallersRunLosesNoIndex) {
  for (int trial = 0; trial < 5; ++trial) {
    WorkerPool pool;
    std::atomic<int> wrong{0};
    std::vector<std::thread> callers;
    for (int c = 0; c < 4; ++c) {
      callers.emplace_back([&] {
        for (int round = 0; round < 200; ++round) {
          std::vector<std::uint64_t> out(40, 0);
          struct Fill {
            std::vector<std::uint64_t>* out;
          } fill{&out};
          pool.Run(
              out.size(), 3,
              [](void* context, std::size_t i) {
                (*static_cast<Fill*>(context)->out)[i] = Work(i);
              },
              &fill);
          if (out != Serial(out.size())) wrong.fetch_add(1);
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2 * trial));
    pool.Stop();
    EXPECT_EQ(pool.helpers(), 0u);
    for (std::thread& caller : callers) caller.join();
    EXPECT_EQ(wrong.load(), 0) << "trial " << trial;
  }
}

#if !defined(__SANITIZE_THREAD__)
// fork() copies only the calling thread: the child's ParallelFor must not wait for the parent's
// helpers. The child exits 0 when its answer is the serial one.
TEST(ParallelFor, AForkChildRunsOnItsCaller) {
  std::vector<std::uint64_t> warm(100);
  ParallelFor(warm.size(), 2, [&](std::size_t i) { warm[i] = Work(i); });  // helpers started
  ASSERT_GE(WorkerPool::Shared().helpers(), 1u);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::vector<std::uint64_t> out(1000, 0);
    ParallelFor(out.size(), 2, [&](std::size_t i) { out[i] = Work(i); });
    _exit(out == Serial(out.size()) ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}
#endif

}  // namespace
}  // namespace affordance::core
