// The knowledge base at scale: 10 000, 100 000 and 1 000 000 instances (--max-instances caps
// the sizes), default LearnerConfig (cascade: descriptor shortlist, then the PrimGeom rerank),
// as the daemon serves it once a base is loaded without its clouds (the default similarities read
// none; engine/ defers them). The base is bench/knowledge_base.h's: synthetic, jittered copies of
// real mOSD learn objects; the queries are jittered copies of 4 objects held out of it.
//
// kb_scale/N: Classify p50/p99 of the queries on one thread, against the exhaustive rerank over
// every instance (extrapolated from a sample of 500 instances: "baseline_extrapolated");
// Learner::Add of every instance ("startup_add_ms", in memory: no store), heap and RSS per
// instance and what the heap holds per instance.
// shortlist_recall/N: the shortlist against the exhaustive answer, i.e. the same cascade with a
// shortlist of every instance (descriptor x rerank over the whole base, both threads): how often
// the shortlist holds the exhaustive nearest neighbour and the exhaustive k nearest, and how
// often the answer (nearest, predicted labels) is the same; also for longer shortlists
// ("by_shortlist": 64 and 256), to show what a longer one buys.
#include <malloc.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "bench/knowledge_base.h"
#include "core/descriptor/shape_descriptor.h"
#include "core/learning/learner.h"

namespace affordance::bench {
namespace {

constexpr std::size_t kDescribedPool = 600;

double HeapBytes() { return static_cast<double>(mallinfo2().uordblks + mallinfo2().hblkhd); }

std::vector<std::size_t> Sizes(const Options& options) {
  std::vector<std::size_t> sizes;
  for (std::size_t n : options.quick ? std::vector<std::size_t>{1000, 10000}
                                     : std::vector<std::size_t>{10000, 100000, 1000000})
    if (!options.max_instances || n <= options.max_instances) sizes.push_back(n);
  return sizes;
}

// What one stored instance holds on the heap, by part (capacities; malloc's own overhead aside).
struct InstanceBytes {
  double descriptor = 0, primitive_points = 0, primitives_other = 0, labels = 0;
};

void Count(const core::Instance& inst, InstanceBytes* b) {
  const core::Representation& r = inst.representation;
  b->descriptor += r.descriptor.capacity() * sizeof(float);
  b->primitives_other += r.primitives.capacity() * sizeof(core::Primitive);
  for (const core::Primitive& p : r.primitives) {
    b->primitive_points += p.points.capacity() * sizeof(core::Point);
    b->primitives_other += p.coefficients.capacity() * sizeof(float);
  }
  for (const std::string& l : inst.labels) b->labels += sizeof(std::string) + l.capacity();
}

// A learner over n instances without clouds, the time its Adds took and the heap it grew by.
struct ScaledBase {
  core::Learner learner{core::LearnerConfig{}};
  double add_ms = 0, heap_bytes = 0, rss_before = 0, rss_after = 0;
  InstanceBytes parts;
};

void BuildBase(const KnowledgeBasePool& pool, std::size_t n, ScaledBase* base) {
  std::mt19937 rng(6);
  base->rss_before = ResidentBytes();
  const double heap_before = HeapBytes();
  constexpr std::size_t kBatch = 10000;  // built and added in batches: the peak stays the base
  std::vector<core::Instance> batch;
  for (std::size_t first = 0; first < n; first += kBatch) {
    batch.clear();
    for (std::size_t i = first; i < std::min(n, first + kBatch); ++i) {
      batch.push_back(PoolInstance(pool, i, &rng, /*with_cloud=*/false));
      Count(batch.back(), &base->parts);
    }
    const double start = NowMs();
    for (core::Instance& inst : batch) base->learner.Add(std::move(inst));
    base->add_ms += NowMs() - start;
  }
  batch.clear();
  batch.shrink_to_fit();
  base->heap_bytes = HeapBytes() - heap_before;
  base->rss_after = ResidentBytes();
}

}  // namespace

void KbScaleCase(const Options& options, std::vector<CaseResult>* results,
                 std::vector<std::string>* notes) {
  const core::LearnerConfig defaults;
  const int queries = options.quick ? 5 : 20;
  std::string why;
  const KnowledgeBasePool& pool = SharedPool(options, kDescribedPool, queries, &why);
  if (pool.described.empty()) {
    notes->push_back("kb_scale: skipped (" + why + ")");
    return;
  }
  for (std::size_t n : Sizes(options)) {
    ScaledBase base;
    BuildBase(pool, n, &base);
    std::vector<double> ms;
    for (const core::Representation& q : pool.queries) {
      const double start = NowMs();
      const auto c = base.learner.Classify(q);
      ms.push_back(NowMs() - start);
      if (!c.ok()) notes->push_back("kb_scale: " + c.status().message());
    }
    // The exhaustive rerank: 500 instances drawn at random (fixed seed: every described object is
    // as likely), the mean scaled to n.
    const std::vector<std::shared_ptr<const core::Instance>> all = base.learner.instances();
    std::mt19937 pick(11);
    std::uniform_int_distribution<std::size_t> any(0, n - 1);
    std::vector<std::size_t> sample(std::min<std::size_t>(500, n));
    for (std::size_t& i : sample) i = any(pick);
    std::vector<double> exhaustive_ms;
    for (int qi = 0; qi < std::min<int>(3, pool.queries.size()); ++qi) {
      const double start = NowMs();
      for (std::size_t i : sample)
        (void)core::Similarity(defaults.rerank, pool.queries[qi], all[i]->representation,
                               defaults.similarity_config);
      exhaustive_ms.push_back((NowMs() - start) / sample.size() * n);
    }
    CaseResult row;
    row.name = "kb_scale/" + std::to_string(n);
    row.ours_ms = Percentile(ms, 0.5);
    row.baseline_ms = Median(exhaustive_ms);
    row.extra = {{"baseline", "exhaustive"},
                 {"instances", n},
                 {"synthetic", true},
                 {"queries", ms.size()},
                 {"ours_p50_ms", Percentile(ms, 0.5)},
                 {"ours_p99_ms", Percentile(ms, 0.99)},
                 {"baseline_extrapolated", true},
                 {"startup_add_ms", base.add_ms},
                 {"heap_per_instance_bytes", base.heap_bytes / n},
                 {"rss_per_instance_bytes", (base.rss_after - base.rss_before) / n},
                 {"rss_total_mb", base.rss_after / 1e6},
                 {"descriptor_bytes_per_instance", base.parts.descriptor / n},
                 {"descriptor_matrix_bytes_per_instance", 49.0 * sizeof(float)},
                 {"primitive_points_bytes_per_instance", base.parts.primitive_points / n},
                 {"primitives_other_bytes_per_instance", base.parts.primitives_other / n},
                 {"labels_bytes_per_instance", base.parts.labels / n}};
    results->push_back(row);
  }
}

void ShortlistRecallCase(const Options& options, std::vector<CaseResult>* results,
                         std::vector<std::string>* notes) {
  const core::LearnerConfig defaults;
  std::string why;
  const KnowledgeBasePool& pool = SharedPool(options, kDescribedPool, options.quick ? 5 : 20, &why);
  if (pool.described.empty()) {
    notes->push_back("shortlist_recall: skipped (" + why + ")");
    return;
  }
  for (std::size_t n : Sizes(options)) {
    ScaledBase base;
    BuildBase(pool, n, &base);
    // The exhaustive answer costs the rerank of every instance: fewer queries at 1M.
    const std::size_t queries = std::min<std::size_t>(pool.queries.size(), n >= 1000000 ? 8 : 20);
    core::LearnerConfig exhaustive = defaults;
    exhaustive.shortlist = static_cast<int>(n);
    exhaustive.threads = 2;
    const std::size_t k = static_cast<std::size_t>(defaults.k);
    const std::vector<std::shared_ptr<const core::Instance>> all = base.learner.instances();
    // Per shortlist length: the truth's nearest held, the same answer, the cascade's time.
    struct Tally {
      int top1_held = 0, same_nearest = 0, same_labels = 0;
      double topk_held = 0;
      std::vector<double> ms;
    };
    const std::vector<int> lengths{defaults.shortlist, 64, 256};
    std::vector<Tally> tally(lengths.size());
    double exhaustive_ms = 0;
    std::vector<float> distance(all.size());
    for (std::size_t qi = 0; qi < queries; ++qi) {
      const core::Representation& q = pool.queries[qi];
      double start = NowMs();
      const auto truth = base.learner.Classify(q, {}, &exhaustive);
      exhaustive_ms += NowMs() - start;
      if (!truth.ok() || truth->nearest.empty()) {
        notes->push_back("shortlist_recall: the exhaustive classification failed");
        continue;
      }
      // Where the truth's nearest rank by descriptor distance (the shortlist's order).
      for (std::size_t i = 0; i < all.size(); ++i)
        distance[i] = core::DescriptorDistance(q.descriptor, all[i]->representation.descriptor);
      const std::size_t truth_k = std::min(k, truth->nearest.size());
      std::vector<std::size_t> rank(truth_k);
      for (std::size_t t = 0; t < truth_k; ++t) {
        const auto inst = base.learner.Find(truth->nearest[t].id);
        const float d = core::DescriptorDistance(q.descriptor, inst->representation.descriptor);
        rank[t] = std::count_if(distance.begin(), distance.end(), [d](float x) { return x < d; });
      }
      for (std::size_t s = 0; s < lengths.size(); ++s) {
        core::LearnerConfig cascade = defaults;
        cascade.shortlist = lengths[s];
        start = NowMs();
        const auto ours = base.learner.Classify(q, {}, &cascade);
        tally[s].ms.push_back(NowMs() - start);
        if (!ours.ok()) continue;
        const auto held = [&](std::size_t t) { return rank[t] < std::size_t(lengths[s]); };
        tally[s].top1_held += held(0);
        std::size_t held_k = 0;
        for (std::size_t t = 0; t < truth_k; ++t) held_k += held(t);
        tally[s].topk_held += double(held_k) / truth_k;
        tally[s].same_nearest += ours->nearest.front().id == truth->nearest.front().id;
        tally[s].same_labels += core::PredictedLabels(*ours) == core::PredictedLabels(*truth);
      }
    }
    const Tally& main_tally = tally.front();
    const int top1_held = main_tally.top1_held, same_nearest = main_tally.same_nearest,
              same_labels = main_tally.same_labels;
    const double topk_held = main_tally.topk_held;
    nlohmann::json by_length = nlohmann::json::array();
    for (std::size_t s = 0; s < lengths.size(); ++s)
      by_length.push_back({{"shortlist", lengths[s]},
                           {"recall_top1", double(tally[s].top1_held) / queries},
                           {"recall_topk", tally[s].topk_held / queries},
                           {"same_nearest", double(tally[s].same_nearest) / queries},
                           {"same_labels", double(tally[s].same_labels) / queries},
                           {"p50_ms", Percentile(tally[s].ms, 0.5)}});
    CaseResult row;
    row.name = "shortlist_recall/" + std::to_string(n);
    row.ours_ms = Percentile(main_tally.ms, 0.5);
    row.baseline_ms = exhaustive_ms / queries;
    row.extra = {{"baseline", "exhaustive"},
                 {"instances", n},
                 {"synthetic", true},
                 {"queries", queries},
                 {"shortlist", defaults.shortlist},
                 {"k", k},
                 {"exhaustive_threads", exhaustive.threads},
                 {"recall_top1", double(top1_held) / queries},
                 {"recall_topk", topk_held / queries},
                 {"same_nearest", double(same_nearest) / queries},
                 {"same_labels", double(same_labels) / queries},
                 {"by_shortlist", by_length}};
    results->push_back(row);
  }
}

}  // namespace affordance::bench
