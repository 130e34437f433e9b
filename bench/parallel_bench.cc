// (f) parallel_classify: the daemon's unit of work, describing a raw OSD object cloud and
// classifying it against a 1 000-instance knowledge base (default cascade), over a batch of
// objects: on one thread (the baseline) and on every core (std::thread::hardware_concurrency, at
// least 2) sharing one learner, as concurrent Classify calls do in affordanced. The ratio is the
// speed-up (one-thread wall time / parallel wall time); "efficiency" is the speed-up per thread.
#include <algorithm>
#include <atomic>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#include "bench/knowledge_base.h"
#include "core/io/cloud_reader.h"
#include "core/learning/learner.h"
#include "core/pipeline/pipeline.h"

namespace affordance::bench {
namespace {

constexpr std::size_t kInstances = 1000;

// Wall time (ms) of describing and classifying every cloud, `threads` workers taking the next
// cloud from a shared counter. Returns -1 if any item failed.
double RunBatch(const std::vector<core::Cloud>& clouds, const core::Learner& learner, int threads) {
  const core::PipelineConfig config;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  const double start = NowMs();
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < clouds.size();) {
      auto representation = core::Describe(clouds[i], config);
      if (!representation.ok() || !learner.Classify(*representation).ok()) failed = true;
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& worker : workers) worker.join();
  return failed ? -1 : NowMs() - start;
}

}  // namespace

void ParallelClassifyCase(const Options& options, std::vector<CaseResult>* results,
                          std::vector<std::string>* notes) {
  const std::string dir = options.data_dir + "/osd/learn/objects";
  std::vector<std::string> files = PcdFilesIn(dir);
  if (files.empty()) {
    notes->push_back("parallel_classify: skipped (no OSD objects in " + dir + ")");
    return;
  }
  std::string why;
  const KnowledgeBasePool& pool = SharedPool(options, options.quick ? 120 : 600, 1, &why);
  if (pool.described.empty()) {
    notes->push_back("parallel_classify: skipped (" + why + ")");
    return;
  }
  files.resize(std::min<std::size_t>(files.size(), options.quick ? 12 : 32));
  std::vector<core::Cloud> clouds;
  for (const std::string& file : files) {
    auto cloud = core::ReadCloudFile(file);
    if (cloud.ok()) clouds.push_back(std::move(*cloud));
  }
  core::Learner learner{core::LearnerConfig{}};
  std::mt19937 rng(9);
  for (std::size_t i = 0; i < kInstances; ++i) learner.Add(PoolInstance(pool, i, &rng));
  const int threads = std::max(2u, std::thread::hardware_concurrency());
  (void)RunBatch(clouds, learner, threads);  // warm-up: builds the kd-trees the reranks use
  std::vector<double> one, all;
  for (int r = 0; r < options.repeats(); ++r) {
    one.push_back(RunBatch(clouds, learner, 1));
    all.push_back(RunBatch(clouds, learner, threads));
  }
  if (*std::min_element(one.begin(), one.end()) < 0 ||
      *std::min_element(all.begin(), all.end()) < 0) {
    notes->push_back("parallel_classify: a describe or classify failed");
    return;
  }
  CaseResult row;
  row.name = "parallel_classify/" + std::to_string(threads) + "_threads";
  row.ours_ms = Median(all);
  row.baseline_ms = Median(one);
  const double speedup = row.baseline_ms / row.ours_ms;
  row.extra = {
      {"threads", threads},      {"clouds", clouds.size()},
      {"instances", kInstances}, {"one_thread_ms_per_cloud", row.baseline_ms / clouds.size()},
      {"speedup", speedup},      {"efficiency", speedup / threads}};
  results->push_back(row);
}

}  // namespace affordance::bench
