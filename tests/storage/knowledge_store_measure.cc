// Measures the knowledge base: CommitTeach latency (p50/p90/p99) and LoadAll time for N
// instances of P points each, on a fresh file or an empty PostgreSQL database (a postgresql://
// URI; scripts/pg-sandbox starts a throwaway server). Not a test: it asserts nothing about time.
//   knowledge_store_measure [instances=1000] [points=2000] [path=/tmp/affordance_measure.db]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "storage/knowledge_store.h"
#include "storage/postgres_locator.h"

namespace {

using Clock = std::chrono::steady_clock;
using affordance::core::Instance;
using affordance::storage::KnowledgeStore;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// A cloud of `points` points, four primitives holding a tenth of them, a 33-float descriptor.
Instance MakeInstance(std::mt19937& rng, std::size_t points) {
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  Instance instance;
  instance.labels = {rng() % 2 ? "graspable" : "pushable"};
  auto& r = instance.representation;
  for (std::size_t i = 0; i < points; ++i) r.cloud.emplace_back(u(rng), u(rng), u(rng));
  for (int t = 0; t < 4; ++t) {
    affordance::core::Primitive p;
    p.type = static_cast<affordance::core::PrimitiveType>(t);
    p.coefficients.assign(t < 2 ? 4 : 7, 0.25f);
    p.points.assign(r.cloud.begin(), r.cloud.begin() + static_cast<long>(points / 40));
    r.primitives.push_back(p);
  }
  r.descriptor.assign(33, 0.5f);
  return instance;
}

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  const int instances = argc > 1 ? std::atoi(argv[1]) : 1000;
  const int points = argc > 2 ? std::atoi(argv[2]) : 2000;
  const std::string path = argc > 3 ? argv[3] : "/tmp/affordance_measure.db";
  if (instances <= 0 || points <= 0) {
    std::fprintf(stderr, "usage: %s [instances] [points] [path]\n", argv[0]);
    return 2;
  }
  const bool postgres = affordance::storage::IsPostgresLocator(path);
  if (!postgres) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
  }

  std::vector<double> commit_ms;
  {
    auto store = KnowledgeStore::Open(path);
    if (!store.ok()) {
      std::fprintf(stderr, "%s\n", store.status().ToString().c_str());
      return 1;
    }
    std::mt19937 rng(1);
    affordance::storage::LearnerState state;
    for (int i = 0; i < instances; ++i) {
      const Instance instance = MakeInstance(rng, static_cast<std::size_t>(points));
      affordance::core::TeachPlan plan;
      plan.store = true;
      state.taught += 1;
      state.class_counts[instance.labels] += 1;
      const auto start = Clock::now();
      auto id = (*store)->CommitTeach(plan, instance, {}, state);
      commit_ms.push_back(Ms(Clock::now() - start));
      if (!id.ok()) {
        std::fprintf(stderr, "%s\n", id.status().ToString().c_str());
        return 1;
      }
    }
    std::printf("store %s: %.1f MB (%s)\n", (*store)->locator().c_str(),
                static_cast<double>((*store)->SizeBytes()) / 1e6,
                postgres ? "pg_database_size" : "database + WAL");
  }
  std::printf("CommitTeach (%d points, %s): p50 %.2f ms, p90 %.2f ms, p99 %.2f ms\n", points,
              postgres ? "PostgreSQL, the server's fsync settings" : "synchronous=FULL",
              Percentile(commit_ms, 0.5), Percentile(commit_ms, 0.9), Percentile(commit_ms, 0.99));

  auto start = Clock::now();
  auto store = KnowledgeStore::Open(path);
  const double open_ms = Ms(Clock::now() - start);
  if (!store.ok()) return 1;
  start = Clock::now();
  auto all = (*store)->LoadAll();
  const double load_ms = Ms(Clock::now() - start);
  if (!all.ok()) {
    std::fprintf(stderr, "%s\n", all.status().ToString().c_str());
    return 1;
  }
  std::printf("Open (%s): %.1f ms; LoadAll of %zu instances: %.1f ms\n",
              postgres ? "connect + schema check" : "with quick_check", open_ms, all->size(),
              load_ms);
  start = Clock::now();
  const auto changes = (*store)->ChangesSince(0);
  std::printf("ChangesSince(0), every instance: %.1f ms (%s)\n", Ms(Clock::now() - start),
              changes.ok() ? "ok" : changes.status().ToString().c_str());
  // Change-feed latency: a second store (another daemon) waits; this one commits. Measured from
  // the commit's return (acknowledged) to the waiter's wake-up.
  std::vector<double> wake_ms;
  auto watcher = KnowledgeStore::Open(path);
  if (watcher.ok() && changes.ok()) {
    std::mt19937 rng(2);
    std::int64_t seq = changes->latest_seq;
    for (int round = 0; round < 20; ++round) {
      std::atomic<bool> ready{false};
      Clock::time_point acknowledged, woke;
      std::thread waiter([&] {
        ready = true;
        auto changed = (*watcher)->WaitForChange(seq, 2000);
        woke = Clock::now();
        if (!changed.ok() || !*changed) woke = Clock::time_point::max();
      });
      while (!ready) std::this_thread::yield();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the waiter is waiting
      affordance::core::TeachPlan plan;
      plan.store = true;
      auto id = (*store)->CommitTeach(plan, MakeInstance(rng, 200), {}, {});
      acknowledged = Clock::now();
      waiter.join();
      if (!id.ok() || woke == Clock::time_point::max()) break;
      wake_ms.push_back(Ms(woke - acknowledged));
      seq += 1;
    }
  }
  if (!wake_ms.empty()) {
    std::printf(
        "WaitForChange on a second store, commit acknowledged -> woken (%zu rounds): "
        "p50 %.2f ms, max %.2f ms\n",
        wake_ms.size(), Percentile(wake_ms, 0.5), Percentile(wake_ms, 1.0));
  }
  if (postgres) return 0;  // backups are pg_dump's
  const std::string backup = path + ".backup";
  std::remove(backup.c_str());
  start = Clock::now();
  const auto backed_up = (*store)->Backup(backup);
  std::printf("Backup (VACUUM INTO + fsync): %.1f ms (%s)\n", Ms(Clock::now() - start),
              backed_up.ok() ? "ok" : backed_up.ToString().c_str());
  std::remove(backup.c_str());
  return 0;
}
