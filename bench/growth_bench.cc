// (e) classify_growth: Classify of one OSD object against knowledge bases of 100 ... 100 000
// instances, default LearnerConfig (cascade: descriptor shortlist, then the exact rerank
// similarity) against the exhaustive configuration (that rerank similarity over every instance:
// the baseline). Rows classify_growth_icp/N do the same with ICP as the rerank similarity.
//
// The knowledge base is bench/knowledge_base.h's pool. The exhaustive baseline is timed over all
// instances up to 1 000 and extrapolated above from a sample (reported as
// "baseline_extrapolated"). Start-up here is Learner::Add of every instance (trees built on first
// use, "startup_add_ms"); "startup_add_build_index_ms" adds building every instance's kd-tree,
// the former eager Add (timed after the queries, so the queries see the lazy learner).
// Memory: heap bytes in use (mallinfo2) per instance: after loading ("heap_per_instance_bytes",
// no tree built), after the queries (the ICP rerank and the exhaustive ICP baseline build the
// trees of the instances they align) and with every tree built ("..._all_trees_bytes").
// bench/startup_bench.cc times the daemon's real start-up path (SQLite store, LoadAll, decode,
// Add).
#include <malloc.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "bench/knowledge_base.h"
#include "core/learning/learner.h"

namespace affordance::bench {
namespace {

constexpr std::size_t kDescribedPool = 600;
constexpr std::size_t kQuickPool = 120;

double HeapBytes() { return static_cast<double>(mallinfo2().uordblks + mallinfo2().hblkhd); }

}  // namespace

void ClassifyGrowthCase(const Options& options, std::vector<CaseResult>* results,
                        std::vector<std::string>* notes) {
  const core::LearnerConfig defaults;
  const std::vector<std::size_t> sizes = options.quick
                                             ? std::vector<std::size_t>{100, 1000}
                                             : std::vector<std::size_t>{100, 1000, 10000, 100000};
  const int queries = options.quick ? 5 : 20;
  std::string why;
  const KnowledgeBasePool& pool = SharedPool(
      options, std::min(options.quick ? kQuickPool : kDescribedPool, sizes.back()), queries, &why);
  if (pool.described.empty()) {
    notes->push_back("classify_growth: skipped (" + why + ")");
    return;
  }
  const std::vector<core::Representation>& query_reps = pool.queries;
  std::mt19937 rng(6);

  for (std::size_t n : sizes) {
    if (options.max_instances && n > options.max_instances) continue;
    const double rss_before = ResidentBytes();
    const double heap_before = HeapBytes();
    std::vector<core::Instance> built;
    built.reserve(n);
    for (std::size_t i = 0; i < n; ++i) built.push_back(PoolInstance(pool, i, &rng));
    core::Learner learner{defaults};
    const double add_start = NowMs();
    for (auto& inst : built) learner.Add(std::move(inst));  // trees built on first use
    const double startup_ms = NowMs() - add_start;
    built.clear();
    built.shrink_to_fit();
    const double rss_after = ResidentBytes();
    const double heap_lazy = HeapBytes() - heap_before;

    std::vector<core::SimilarityKind> reranks{defaults.rerank};
    if (defaults.rerank != core::SimilarityKind::kIcp)
      reranks.push_back(core::SimilarityKind::kIcp);
    for (const core::SimilarityKind rerank : reranks) {
      core::LearnerConfig cascade = defaults;
      cascade.rerank = rerank;
      std::vector<double> cascade_ms;
      for (const auto& q : query_reps) {
        const double start = NowMs();
        const auto c = learner.Classify(q, {}, &cascade);
        cascade_ms.push_back(NowMs() - start);
        if (!c.ok()) notes->push_back("classify_growth: " + c.status().message());
      }
      // Exhaustive: every instance through the rerank similarity. All instances up to 1 000 (on
      // a few queries); above, a sample of 500 instances and the mean scaled to n.
      core::LearnerConfig exhaustive = defaults;
      exhaustive.similarity = rerank;
      const bool sample = n > 1000;
      std::vector<double> exhaustive_ms;
      const int exhaustive_queries = std::min<int>(query_reps.size(), options.quick ? 1 : 3);
      for (int qi = 0; qi < exhaustive_queries; ++qi) {
        const auto& q = query_reps[qi];
        const double start = NowMs();
        if (!sample) {
          (void)learner.Classify(q, {}, &exhaustive);
          exhaustive_ms.push_back(NowMs() - start);
          continue;
        }
        const std::size_t stride = n / 500;
        std::size_t count = 0;
        for (std::size_t i = 0; i < n; i += stride, ++count)
          (void)core::Similarity(rerank, q, learner.IndexedInstance(i).representation,
                                 exhaustive.similarity_config);
        exhaustive_ms.push_back((NowMs() - start) / count * n);
      }
      CaseResult row;
      row.name =
          std::string(rerank == defaults.rerank ? "classify_growth/" : "classify_growth_icp/") +
          std::to_string(n);
      row.ours_ms = Percentile(cascade_ms, 0.5);
      row.baseline_ms = Median(exhaustive_ms);
      row.extra = {{"instances", n},
                   {"rerank", core::SimilarityKindName(rerank)},
                   {"queries", cascade_ms.size()},
                   {"ours_p50_ms", Percentile(cascade_ms, 0.5)},
                   {"ours_p99_ms", Percentile(cascade_ms, 0.99)},
                   {"baseline_extrapolated", sample},
                   {"baseline_queries", exhaustive_ms.size()},
                   {"rss_per_instance_bytes", (rss_after - rss_before) / n},
                   {"rss_total_mb", rss_after / 1e6},
                   {"startup_add_ms", startup_ms},
                   {"heap_per_instance_bytes", heap_lazy / n},
                   {"indexed_instances", learner.IndexedCount()},
                   {"described_distinct", std::min(n, pool.described.size())},
                   {"describe_ms_per_instance", pool.describe_ms_per_instance}};
      results->push_back(row);
    }
    // The former eager Add: every instance's tree built (and the memory it then takes).
    const double heap_queried = HeapBytes() - heap_before;
    const double index_start = NowMs();
    for (std::size_t i = 0; i < learner.size(); ++i) (void)learner.IndexedInstance(i);
    const double index_ms = NowMs() - index_start;
    const double heap_all = HeapBytes() - heap_before;
    for (std::size_t r = results->size() - reranks.size(); r < results->size(); ++r) {
      auto& extra = (*results)[r].extra;
      extra["startup_add_build_index_ms"] = startup_ms + index_ms;
      extra["heap_per_instance_all_trees_bytes"] = heap_all / n;
      extra["heap_per_instance_after_queries_bytes"] = heap_queried / n;
    }
  }
}

}  // namespace affordance::bench
