// (e) classify_growth: Classify of one OSD object against knowledge bases of 100 ... 100 000
// instances, default LearnerConfig (cascade: descriptor shortlist, then the exact rerank
// similarity) against the exhaustive configuration (that rerank similarity over every instance:
// the baseline). Rows classify_growth_icp/N do the same with ICP as the rerank similarity.
//
// The knowledge base: jittered copies of the real mOSD objects (random rigid motion of up to
// 10 deg / 2 cm and 2 mm Gaussian noise on the raw points, then core::Describe). Describing
// 100 000 clouds would take most of an hour, so at most kDescribedPool copies are described; a
// larger base repeats them with a second jitter applied to the described representation (rigid
// motion of the preprocessed cloud, noise of 1e-3 on the descriptor): every instance owns its
// own points, descriptor and kd-tree, so memory and search cost are those of distinct instances.
// The exhaustive baseline is timed over all instances up to 1 000 and extrapolated above from a
// sample (reported as "baseline_extrapolated"). Start-up is Learner::Add of every instance with its
// index rebuilt (BuildIndex), without storage::KnowledgeStore::LoadAll (not in this build).
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#include "core/learning/learner.h"
#include "core/pipeline/pipeline.h"

namespace affordance::bench {
namespace {

constexpr std::size_t kDescribedPool = 600;
constexpr std::size_t kQuickPool = 120;

double NowMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Resident set size in bytes (VmRSS of /proc/self/status), 0 if unknown.
double ResidentBytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      status >> kb;
      return kb * 1024.0;
    }
    status.ignore(1 << 12, '\n');
  }
  return 0;
}

Eigen::Matrix4f RandomMotion(std::mt19937* rng, float max_angle_deg, float max_shift_m,
                             const core::Point& pivot) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  const Eigen::Vector3f axis = Eigen::Vector3f(u(*rng), u(*rng), u(*rng)).normalized();
  const float angle = u(*rng) * max_angle_deg * float(M_PI) / 180.f;
  const Eigen::Vector3f shift(u(*rng) * max_shift_m, u(*rng) * max_shift_m, u(*rng) * max_shift_m);
  const Eigen::Affine3f motion = Eigen::Translation3f(pivot + shift) *
                                 Eigen::AngleAxisf(angle, axis) * Eigen::Translation3f(-pivot);
  return motion.matrix();
}

core::Point Centroid(const core::Points& points) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (const auto& p : points) sum += p;
  return sum / float(std::max<std::size_t>(points.size(), 1));
}

core::Points Jittered(const core::Points& points, std::mt19937* rng, float noise_m) {
  const Eigen::Matrix4f T = RandomMotion(rng, 10.f, 0.02f, Centroid(points));
  std::normal_distribution<float> noise(0.f, noise_m);
  core::Points out;
  out.reserve(points.size());
  for (const auto& p : points) {
    const core::Point q = T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>();
    out.emplace_back(q + core::Point(noise(*rng), noise(*rng), noise(*rng)));
  }
  return out;
}

core::Cloud AsCloud(core::Points points) {
  core::Cloud cloud;
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.points = std::move(points);
  return cloud;
}

// A described jittered copy of the object; false if Describe refuses it.
bool DescribeCopy(const core::Points& raw, std::mt19937* rng, core::Representation* out) {
  core::StatusOr<core::Representation> r =
      core::Describe(AsCloud(Jittered(raw, rng, 0.002f)), core::PipelineConfig{});
  if (!r.ok()) return false;
  *out = std::move(*r);
  out->tree.reset();  // Learner::Add rebuilds it: each instance owns its index
  return true;
}

// A second, cheap jitter of a described instance: new rigid pose of its cloud and primitives'
// points are kept, descriptor perturbed slightly (no exact ties in the shortlist).
core::Representation Rejittered(const core::Representation& base, std::mt19937* rng) {
  core::Representation copy = base;
  copy.cloud = Jittered(base.cloud, rng, 0.0005f);
  std::normal_distribution<float> noise(0.f, 1e-3f);
  for (float& v : copy.descriptor) v += noise(*rng);
  copy.tree.reset();
  return copy;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1);
  return v[i];
}

}  // namespace

void ClassifyGrowthCase(const Options& options, std::vector<CaseResult>* results,
                        std::vector<std::string>* notes) {
  const core::LearnerConfig defaults;
  const std::string dir = options.data_dir + "/osd/learn/objects/";
  std::vector<std::string> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".pcd") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.size() < 4) {
    notes->push_back("classify_growth: skipped (no mOSD objects in " + dir + ")");
    return;
  }
  std::vector<core::Points> objects;
  for (const auto& f : files) objects.push_back(LoadPcdPoints(f));
  // The query objects are held out of the knowledge base.
  const std::size_t query_objects = 4;
  std::mt19937 rng(5);

  const std::vector<std::size_t> sizes = options.quick
                                             ? std::vector<std::size_t>{100, 1000}
                                             : std::vector<std::size_t>{100, 1000, 10000, 100000};
  const int queries = options.quick ? 5 : 20;
  std::vector<core::Representation> query_reps;
  for (int q = 0; q < queries; ++q) {
    core::Representation r;
    if (DescribeCopy(objects[q % query_objects], &rng, &r)) {
      r.BuildIndex();
      query_reps.push_back(std::move(r));
    }
  }
  // The described pool, grown as needed.
  std::vector<std::pair<core::Representation, std::string>> pool;
  const std::size_t pool_size = std::min(options.quick ? kQuickPool : kDescribedPool, sizes.back());
  const double describe_start = NowMs();
  for (std::size_t i = 0; pool.size() < pool_size && i < 4 * pool_size; ++i) {
    const std::size_t object = query_objects + i % (objects.size() - query_objects);
    core::Representation r;
    if (DescribeCopy(objects[object], &rng, &r))
      pool.emplace_back(std::move(r), std::filesystem::path(files[object]).stem().string());
  }
  const double describe_ms = (NowMs() - describe_start) / std::max<std::size_t>(pool.size(), 1);

  for (std::size_t n : sizes) {
    const double rss_before = ResidentBytes();
    std::vector<core::Instance> built;
    built.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      core::Instance inst;
      inst.id = static_cast<core::InstanceId>(i + 1);
      const auto& [rep, label] = pool[i % pool.size()];
      inst.representation = i < pool.size() ? rep : Rejittered(rep, &rng);
      inst.representation.tree.reset();
      inst.labels = {label};
      built.push_back(std::move(inst));
    }
    core::Learner learner{defaults};
    const double add_start = NowMs();
    for (auto& inst : built) learner.Add(std::move(inst));  // builds each index
    const double startup_ms = NowMs() - add_start;
    built.clear();
    built.shrink_to_fit();
    const double rss_after = ResidentBytes();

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
          (void)core::Similarity(rerank, q, learner.instances()[i]->representation,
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
                   {"startup_add_build_index_ms", startup_ms},
                   {"described_distinct", std::min(n, pool.size())},
                   {"describe_ms_per_instance", describe_ms}};
      results->push_back(row);
    }
  }
}

}  // namespace affordance::bench
