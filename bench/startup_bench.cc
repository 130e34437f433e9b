// (f) startup_store: the daemon's start-up path on a real SQLite knowledge base of 1 000 / 10 000
// / 100 000 instances (quick: 1 000): KnowledgeStore::Open (with quick_check, as the daemon),
// LoadAll (read, CRC32, decode), LoadLearnerState, then Learner::Add of every instance, as
// AffordanceService::Load does. Ours: a file with 32 KiB pages (StoreOptions default) and Add
// leaving each kd-tree to be built on first use (the daemon's default). Baseline: the former
// path, same instances, same run: a file with SQLite's 4 KiB pages and the eager Add
// (IndexBuild::kEager). "eager_32k_total_ms" and "lazy_4k_total_ms" show each change alone.
// The instances are bench/knowledge_base.h's pool, written once per size and format with
// durable=false (synchronous=OFF: the write is not what is timed). Then Classify p50/p99 (default
// cascade and ICP rerank) on the lazily built learner: its first queries pay for the trees they
// need. Memory: heap bytes in use (mallinfo2) held by the learner per instance, and the file's
// size.
#include <malloc.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "bench/knowledge_base.h"
#include "core/learning/learner.h"
#include "storage/knowledge_store.h"

namespace affordance::bench {
namespace {

double HeapBytes() { return static_cast<double>(mallinfo2().uordblks + mallinfo2().hblkhd); }

struct StartUp {
  bool ok = false;
  std::string error;
  double open_ms = 0, load_all_ms = 0, state_ms = 0, add_ms = 0;
  double total_ms() const { return open_ms + load_all_ms + state_ms + add_ms; }
  double learner_heap_bytes = 0;
};

// The daemon's path (server/daemon.cc + AffordanceService::Load) into *learner.
StartUp RunStartUp(const std::string& path, core::Learner::IndexBuild build,
                   core::Learner* learner) {
  StartUp s;
  const double heap_before = HeapBytes();
  double t = NowMs();
  auto store = storage::KnowledgeStore::Open(path);
  if (!store.ok()) {
    s.error = store.status().ToString();
    return s;
  }
  s.open_ms = NowMs() - t;
  t = NowMs();
  auto stored = (*store)->LoadAll();
  if (!stored.ok()) {
    s.error = stored.status().ToString();
    return s;
  }
  s.load_all_ms = NowMs() - t;
  t = NowMs();
  auto state = (*store)->LoadLearnerState();
  if (!state.ok()) {
    s.error = state.status().ToString();
    return s;
  }
  s.state_ms = NowMs() - t;
  t = NowMs();
  for (storage::StoredInstance& stored_instance : *stored)
    learner->Add(std::move(stored_instance.instance), build);
  learner->RestoreState(state->class_counts, state->taught);
  s.add_ms = NowMs() - t;
  stored->clear();
  stored->shrink_to_fit();
  store->reset();
  s.learner_heap_bytes = HeapBytes() - heap_before;
  s.ok = true;
  return s;
}

}  // namespace

void StartupStoreCase(const Options& options, std::vector<CaseResult>* results,
                      std::vector<std::string>* notes) {
  const std::vector<std::size_t> sizes = options.quick
                                             ? std::vector<std::size_t>{1000}
                                             : std::vector<std::size_t>{1000, 10000, 100000};
  const int queries = options.quick ? 5 : 20;
  std::string why;
  const KnowledgeBasePool& pool = SharedPool(options, options.quick ? 120 : 600, queries, &why);
  if (pool.described.empty()) {
    notes->push_back("startup_store: skipped (" + why + ")");
    return;
  }
  std::string templ =
      (std::filesystem::temp_directory_path() / "affordance-startup-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) {
    notes->push_back("startup_store: skipped (cannot create a temporary directory)");
    return;
  }
  const std::filesystem::path dir = templ;
  for (std::size_t n : sizes) {
    if (options.max_instances && n > options.max_instances) continue;
    const std::string path = (dir / ("kb-" + std::to_string(n) + ".db")).string();
    // Write the knowledge base as the daemon's Teach would (one CommitTeach per instance), once
    // in the current format (32 KiB pages) and once in the former (SQLite's 4 KiB default).
    const std::string path_4k = (dir / ("kb-" + std::to_string(n) + "-4k.db")).string();
    double write_ms = 0;
    std::int64_t file_bytes = 0, file_bytes_4k = 0;
    bool failed = false;
    for (const bool former : {false, true}) {
      storage::StoreOptions bulk;
      bulk.durable = false;
      if (former) bulk.new_file_page_size = 4096;
      auto store = storage::KnowledgeStore::Open(former ? path_4k : path, bulk);
      if (!store.ok()) {
        notes->push_back("startup_store: " + store.status().ToString());
        failed = true;
        break;
      }
      storage::LearnerState state;
      core::TeachPlan plan;
      plan.store = true;
      std::mt19937 write_rng(7 + n);  // both files hold the same instances
      const double start = NowMs();
      for (std::size_t i = 0; i < n && !failed; ++i) {
        core::Instance inst = PoolInstance(pool, i, &write_rng);
        ++state.class_counts[inst.labels];
        ++state.taught;
        storage::InstanceMetadata meta;
        meta.name = inst.labels.front() + "-" + std::to_string(i);
        auto id = (*store)->CommitTeach(plan, inst, meta, state);
        if (!id.ok()) {
          notes->push_back("startup_store: write: " + id.status().ToString());
          failed = true;
        }
      }
      if (!former) write_ms = NowMs() - start;
      (former ? file_bytes_4k : file_bytes) = (*store)->SizeBytes();
    }
    if (failed) break;
    const int repeats = n <= 1000 ? options.repeats() : 1;
    std::vector<double> eager_ms, lazy_ms;
    StartUp eager, lazy, eager_32k, lazy_4k;
    for (int r = 0; r < repeats; ++r) {
      {
        core::Learner learner{core::LearnerConfig{}};
        eager = RunStartUp(path_4k, core::Learner::IndexBuild::kEager, &learner);  // former path
        eager_ms.push_back(eager.total_ms());
      }
      if (r + 1 < repeats) {
        core::Learner learner{core::LearnerConfig{}};
        lazy = RunStartUp(path, core::Learner::IndexBuild::kLazy, &learner);
        lazy_ms.push_back(lazy.total_ms());
      }
    }
    {  // each change alone
      core::Learner a{core::LearnerConfig{}}, b{core::LearnerConfig{}};
      eager_32k = RunStartUp(path, core::Learner::IndexBuild::kEager, &a);
      lazy_4k = RunStartUp(path_4k, core::Learner::IndexBuild::kLazy, &b);
    }
    // The last lazy start-up keeps its learner for the queries.
    core::Learner learner{core::LearnerConfig{}};
    lazy = RunStartUp(path, core::Learner::IndexBuild::kLazy, &learner);
    lazy_ms.push_back(lazy.total_ms());
    if (!eager.ok || !lazy.ok || !eager_32k.ok || !lazy_4k.ok) {
      notes->push_back("startup_store: " + eager.error + lazy.error + eager_32k.error +
                       lazy_4k.error);
      break;
    }
    CaseResult row;
    row.name = "startup_store/" + std::to_string(n);
    row.ours_ms = Median(lazy_ms);
    row.baseline_ms = Median(eager_ms);
    row.extra = {{"instances", learner.size()},
                 {"open_quick_check_ms", lazy.open_ms},
                 {"load_all_ms", lazy.load_all_ms},
                 {"load_state_ms", lazy.state_ms},
                 {"add_lazy_ms", lazy.add_ms},
                 {"add_eager_ms", eager.add_ms},
                 {"eager_4k_open_ms", eager.open_ms},
                 {"eager_4k_load_all_ms", eager.load_all_ms},
                 {"eager_32k_total_ms", eager_32k.total_ms()},
                 {"lazy_4k_total_ms", lazy_4k.total_ms()},
                 {"file_4k_mb", file_bytes_4k / 1e6},
                 {"repeats", repeats},
                 {"heap_per_instance_bytes", lazy.learner_heap_bytes / n},
                 {"heap_per_instance_eager_bytes", eager.learner_heap_bytes / n},
                 {"file_bytes_per_instance", double(file_bytes) / n},
                 {"file_mb", file_bytes / 1e6},
                 {"write_ms", write_ms}};
    for (const core::SimilarityKind rerank :
         {core::LearnerConfig{}.rerank, core::SimilarityKind::kIcp}) {
      core::LearnerConfig config;
      config.rerank = rerank;
      std::vector<double> ms;
      for (const auto& q : pool.queries) {
        const double start = NowMs();
        const auto c = learner.Classify(q, {}, &config);
        ms.push_back(NowMs() - start);
        if (!c.ok()) notes->push_back("startup_store: " + c.status().message());
      }
      const std::string key = std::string("classify_") + core::SimilarityKindName(rerank);
      row.extra[key + "_p50_ms"] = Percentile(ms, 0.5);
      row.extra[key + "_p99_ms"] = Percentile(ms, 0.99);
      row.extra[key + "_first_ms"] = ms.empty() ? 0 : ms.front();
    }
    row.extra["indexed_after_queries"] = learner.IndexedCount();
    results->push_back(row);
    std::error_code ignored;
    for (const std::string& p : {path, path_4k})
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(p + suffix, ignored);
  }
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
}

}  // namespace affordance::bench
