// (g) store_backends: the knowledge base on PostgreSQL (ours: the fleet backend) beside the
// SQLite file (baseline: the embedded default), same instances, same run. Rows per size N
// (1 000 and 10 000, --max-instances caps; quick: 200): the p50 of a durable Teach commit
// (CommitTeach of one new instance while the base grows from 0 to N), LoadAll of the N instances
// (median of repeats), and the change feed's wake-up: a second store waits (WaitForChange) while
// the first commits, timed from the commit's acknowledgement to the wake-up (PostgreSQL
// LISTEN/NOTIFY, SQLite polling). The server is a throwaway PostgreSQL 15 that scripts/pg-sandbox
// starts in a temporary directory (fsync on, Unix socket, as nobody under root) and stops at the
// end; without PostgreSQL installed the case is skipped. Instances: bench/knowledge_base.h's pool.
#include <stdlib.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_util.h"
#include "bench/knowledge_base.h"
#include "bench/pg_sandbox.h"
#include "storage/knowledge_store.h"

namespace affordance::bench {
namespace {

struct BackendFigures {
  std::string error;
  std::vector<double> commit_ms, load_all_ms, wake_ms;
};

BackendFigures Measure(const std::string& locator, const KnowledgeBasePool& pool, std::size_t n,
                       int repeats) {
  BackendFigures f;
  auto store = storage::KnowledgeStore::Open(locator);
  auto watcher = storage::KnowledgeStore::Open(locator);
  if (!store.ok() || !watcher.ok()) {
    f.error = (store.ok() ? watcher.status() : store.status()).ToString();
    return f;
  }
  std::mt19937 rng(7);
  storage::LearnerState state;
  core::TeachPlan plan;
  plan.store = true;
  for (std::size_t i = 0; i < n; ++i) {
    const core::Instance instance = PoolInstance(pool, i, &rng);
    state.taught += 1;
    const double start = NowMs();
    auto id = (*store)->CommitTeach(plan, instance, {}, state);
    f.commit_ms.push_back(NowMs() - start);
    if (!id.ok()) {
      f.error = id.status().ToString();
      return f;
    }
  }
  for (int r = 0; r < repeats; ++r) {
    const double start = NowMs();
    auto all = (*store)->LoadAll();
    f.load_all_ms.push_back(NowMs() - start);
    if (!all.ok() || all->size() != n) {
      f.error = all.ok() ? "LoadAll answered a wrong count" : all.status().ToString();
      return f;
    }
  }
  auto head = (*store)->ChangesSince(static_cast<std::int64_t>(n));
  std::int64_t seq = head.ok() ? head->latest_seq : 0;
  for (int round = 0; round < 3 * repeats; ++round) {
    std::atomic<bool> ready{false};
    double woke = -1;
    std::thread waiter([&] {
      ready = true;
      auto changed = (*watcher)->WaitForChange(seq, 2000);
      if (changed.ok() && *changed) woke = NowMs();
    });
    while (!ready) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the waiter is waiting
    auto id = (*store)->CommitTeach(plan, PoolInstance(pool, round, &rng), {}, state);
    const double acknowledged = NowMs();
    waiter.join();
    if (!id.ok() || woke < 0) {
      f.error = id.ok() ? "WaitForChange did not wake within 2 s" : id.status().ToString();
      return f;
    }
    f.wake_ms.push_back(std::max(0.0, woke - acknowledged));
    seq += 1;
  }
  return f;
}

}  // namespace

void StoreBackendsCase(const Options& options, std::vector<CaseResult>* results,
                       std::vector<std::string>* notes) {
  const std::vector<std::size_t> sizes =
      options.quick ? std::vector<std::size_t>{200} : std::vector<std::size_t>{1000, 10000};
  std::string why;
  const KnowledgeBasePool& pool = SharedPool(options, options.quick ? 40 : 120, 0, &why);
  if (pool.described.empty()) {
    notes->push_back("store_backends: skipped (" + why + ")");
    return;
  }
  std::string templ =
      (std::filesystem::temp_directory_path() / "affordance-backends-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) {
    notes->push_back("store_backends: skipped (cannot create a temporary directory)");
    return;
  }
  const std::filesystem::path dir = templ;
  const std::string server_dir = templ + "-pg";  // beside it: under root, nobody must reach it
  const std::string uri = StartPgSandbox(server_dir, "bench");
  if (uri.empty()) {
    notes->push_back("store_backends: skipped (no PostgreSQL 15: scripts/pg-sandbox failed)");
  } else {
    for (std::size_t n : sizes) {
      if (options.max_instances && n > options.max_instances) continue;
      const std::string database = "bench_" + std::to_string(n);
      const std::string locator = StartPgSandbox(server_dir, database);  // a fresh database
      const BackendFigures sqlite =
          Measure((dir / (database + ".db")).string(), pool, n, options.repeats());
      const BackendFigures postgres = Measure(locator, pool, n, options.repeats());
      if (!sqlite.error.empty() || !postgres.error.empty()) {
        notes->push_back("store_backends: " + sqlite.error + postgres.error);
        continue;
      }
      const std::string size = std::to_string(n);
      const struct {
        const char* name;
        const std::vector<double>& ours;
        const std::vector<double>& baseline;
      } rows[] = {{"store_teach_commit_p50_", postgres.commit_ms, sqlite.commit_ms},
                  {"store_load_all_", postgres.load_all_ms, sqlite.load_all_ms},
                  {"store_change_wake_p50_", postgres.wake_ms, sqlite.wake_ms}};
      for (const auto& r : rows)
        results->push_back(PostgresAgainstSqlite(std::string(r.name) + size, r.ours, r.baseline));
    }
    StopPgSandbox(server_dir);
  }
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
  std::filesystem::remove_all(server_dir, ignored);
}

}  // namespace affordance::bench
