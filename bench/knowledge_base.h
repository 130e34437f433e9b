#pragma once
// The synthetic knowledge base shared by the growth and start-up cases: jittered copies of the
// real mOSD objects (random rigid motion of up to 10 deg / 2 cm and 2 mm Gaussian noise on the
// raw points, then core::Describe). Describing 100 000 clouds would take most of an hour, so at
// most a pool of copies is described; a larger base repeats them with a second jitter applied to
// the described representation (rigid motion of the preprocessed cloud, noise of 1e-3 on the
// descriptor): every instance owns its own points and descriptor, so memory and search cost are
// those of distinct instances.
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench/bench_util.h"
#include "core/learning/instance.h"
#include "core/pipeline/representation.h"

namespace affordance::bench {

struct KnowledgeBasePool {
  std::vector<std::pair<core::Representation, std::string>> described;  // (rep, label), no tree
  std::vector<core::Representation> queries;  // held-out objects, index built
  std::size_t distinct_objects = 0;
  double describe_ms_per_instance = 0;
};

// Builds (once per process and options; later calls return the same pool, grown if asked for
// more) `pool_size` described copies and `queries` queries. Empty pool when the mOSD objects
// are absent (*why says so).
const KnowledgeBasePool& SharedPool(const Options& options, std::size_t pool_size, int queries,
                                    std::string* why);

// Instance i (id i + 1) of a knowledge base drawn from the pool; its tree is not built. Without
// its cloud (as a base loaded for the similarities that read none) when !with_cloud.
core::Instance PoolInstance(const KnowledgeBasePool& pool, std::size_t i, std::mt19937* rng,
                            bool with_cloud = true);

double NowMs();
double ResidentBytes();  // VmRSS of /proc/self/status, 0 if unknown
double Percentile(std::vector<double> v, double q);

}  // namespace affordance::bench
