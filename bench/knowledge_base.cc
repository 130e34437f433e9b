#include "bench/knowledge_base.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "bench/clouds.h"
#include "core/pipeline/pipeline.h"

namespace affordance::bench {
namespace {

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
  out->tree.reset();  // the learner builds it: each instance owns its index
  return true;
}

// A second, cheap jitter of a described instance: new rigid pose of its cloud and primitives'
// points are kept, descriptor perturbed slightly (no exact ties in the shortlist).
core::Representation Rejittered(const core::Representation& base, std::mt19937* rng,
                                bool with_cloud) {
  core::Representation copy;
  copy.primitives = base.primitives;
  copy.descriptor = base.descriptor;
  if (with_cloud) copy.cloud = Jittered(base.cloud, rng, 0.0005f);
  std::normal_distribution<float> noise(0.f, 1e-3f);
  for (float& v : copy.descriptor) v += noise(*rng);
  copy.tree.reset();
  return copy;
}

struct PoolState {
  KnowledgeBasePool pool;
  std::vector<core::Points> objects;
  std::vector<std::string> files;
  std::mt19937 rng{5};
  std::size_t attempts = 0;
  bool loaded = false;
};

}  // namespace

double NowMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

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

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1);
  return v[i];
}

const KnowledgeBasePool& SharedPool(const Options& options, std::size_t pool_size, int queries,
                                    std::string* why) {
  static std::map<std::pair<std::string, bool>, PoolState> states;
  PoolState& s = states[{options.data_dir, options.quick}];
  constexpr std::size_t kQueryObjects = 4;  // held out of the knowledge base
  if (!s.loaded) {
    s.loaded = true;
    const std::string dir = options.data_dir + "/osd/learn/objects/";
    s.files = PcdFilesIn(dir);
    if (s.files.size() > kQueryObjects)
      for (const auto& f : s.files) s.objects.push_back(LoadPcdPoints(f));
  }
  if (s.objects.size() <= kQueryObjects) {
    *why = "no mOSD objects in " + options.data_dir + "/osd/learn/objects/";
    return s.pool;
  }
  while (static_cast<int>(s.pool.queries.size()) < queries) {
    core::Representation r;
    if (DescribeCopy(s.objects[s.pool.queries.size() % kQueryObjects], &s.rng, &r)) {
      r.BuildIndex();
      s.pool.queries.push_back(std::move(r));
    }
  }
  const double start = NowMs();
  const std::size_t before = s.pool.described.size();
  for (; s.pool.described.size() < pool_size && s.attempts < 4 * pool_size; ++s.attempts) {
    const std::size_t object = kQueryObjects + s.attempts % (s.objects.size() - kQueryObjects);
    core::Representation r;
    if (DescribeCopy(s.objects[object], &s.rng, &r))
      s.pool.described.emplace_back(std::move(r),
                                    std::filesystem::path(s.files[object]).stem().string());
  }
  if (s.pool.described.size() > before)
    s.pool.describe_ms_per_instance = (NowMs() - start) / (s.pool.described.size() - before);
  s.pool.distinct_objects = s.objects.size() - kQueryObjects;
  return s.pool;
}

core::Instance PoolInstance(const KnowledgeBasePool& pool, std::size_t i, std::mt19937* rng,
                            bool with_cloud) {
  core::Instance inst;
  inst.id = static_cast<core::InstanceId>(i + 1);
  const auto& [rep, label] = pool.described[i % pool.described.size()];
  inst.representation = i < pool.described.size() ? rep : Rejittered(rep, rng, with_cloud);
  inst.representation.tree.reset();
  if (!with_cloud) core::Points().swap(inst.representation.cloud);
  inst.labels = {label};
  return inst;
}

}  // namespace affordance::bench
