// affordance_scene_stages: SegmentScene (the daemon's default SceneConfig) on raw frames, in
// process, stage by stage, and a digest of every answer. For each frame: --repeat runs, the median
// of every stage of SegmentationProfile and of the whole call, the number of objects; then the
// median over the frames and the slowest frames. --digest FILE writes one line per frame (its
// name, the objects' count and an FNV-1a hash of the support plane and of every object's indices,
// centroid and box, bytes as computed): two builds' files are equal exactly when their answers are
// bit-identical on those frames. Beside the wall times (which a loaded machine inflates), the
// call's CPU time on the calling thread ("caller cpu": on idle cores, the wall time of the call
// less the waits for the other thread) and in all threads ("all cpu": the work).
//   affordance_scene_stages [--repeat N] [--digest FILE] FRAME.pcd [FRAME.pcd ...]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/scene/scene.h"

namespace {

using affordance::core::SceneSegmentation;

class Fnv1a {
 public:
  template <typename T>
  void Add(const T* data, std::size_t count) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < count * sizeof(T); ++i) hash_ = (hash_ ^ bytes[i]) * 1099511628211u;
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037u;
};

std::uint64_t Digest(const SceneSegmentation& s) {
  Fnv1a h;
  const char has_support = s.has_support ? 1 : 0;
  h.Add(&has_support, 1);
  h.Add(s.support.normal.data(), 3);
  h.Add(&s.support.offset, 1);
  h.Add(&s.support.inlier_points, 1);
  for (const auto& object : s.objects) {
    const std::uint64_t n = object.indices.size();
    h.Add(&n, 1);
    h.Add(object.indices.data(), object.indices.size());
    h.Add(object.centroid.data(), 3);
    h.Add(object.box.centre.data(), 3);
    h.Add(object.box.axes.data(), 9);
    h.Add(object.box.extents.data(), 3);
  }
  return h.value();
}

double CpuMs(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Stages {
  std::vector<double> voxel_grid, support, clusters, merge, objects, total, caller_cpu, all_cpu;
  void Add(const affordance::core::SegmentationProfile& p, double total_ms, double caller_ms,
           double all_ms) {
    caller_cpu.push_back(caller_ms);
    all_cpu.push_back(all_ms);
    voxel_grid.push_back(p.voxel_grid_ms);
    support.push_back(p.support_ms);
    clusters.push_back(p.clusters_ms);
    merge.push_back(p.merge_ms);
    objects.push_back(p.objects_ms);
    total.push_back(total_ms);
  }
};

void PrintRow(const std::string& name, const Stages& s, std::size_t objects) {
  std::printf("%-28s %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %10.2f %8.2f %8zu\n", name.c_str(),
              Median(s.voxel_grid), Median(s.support), Median(s.clusters), Median(s.merge),
              Median(s.objects), Median(s.total), Median(s.caller_cpu), Median(s.all_cpu), objects);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  std::string digest_path;
  std::vector<std::string> frames;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--digest" && i + 1 < argc) {
      digest_path = argv[++i];
    } else if (a.rfind("--", 0) == 0) {
      std::fprintf(stderr,
                   "usage: affordance_scene_stages [--repeat N] [--digest FILE] FRAME...\n");
      return 2;
    } else {
      frames.push_back(a);
    }
  }
  if (frames.empty()) {
    std::fprintf(stderr, "affordance_scene_stages: no frame given\n");
    return 2;
  }
  const affordance::core::SceneConfig config;
  std::ofstream digest;
  if (!digest_path.empty()) digest.open(digest_path);
  std::printf("%-28s %8s %8s %8s %8s %8s %8s %10s %8s %8s\n", "frame (median ms)", "voxels",
              "support", "clusters", "merge", "objects", "total", "caller cpu", "all cpu", "found");
  Stages all;
  std::vector<std::pair<double, std::string>> slowest;
  for (const std::string& path : frames) {
    auto cloud = affordance::core::ReadCloudFile(path);
    if (!cloud.ok()) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), cloud.status().ToString().c_str());
      return 1;
    }
    Stages stages;
    std::uint64_t hash = 0;
    std::size_t objects = 0;
    for (int r = 0; r < repeat; ++r) {
      const double caller_start = CpuMs(CLOCK_THREAD_CPUTIME_ID);
      const double all_start = CpuMs(CLOCK_PROCESS_CPUTIME_ID);
      const auto start = std::chrono::steady_clock::now();
      auto scene = affordance::core::SegmentScene(*cloud, config);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      const double caller_ms = CpuMs(CLOCK_THREAD_CPUTIME_ID) - caller_start;
      const double all_ms = CpuMs(CLOCK_PROCESS_CPUTIME_ID) - all_start;
      if (!scene.ok()) {
        std::fprintf(stderr, "%s: %s\n", path.c_str(), scene.status().ToString().c_str());
        return 1;
      }
      stages.Add(scene->profile, ms, caller_ms, all_ms);
      hash = Digest(*scene);
      objects = scene->objects.size();
    }
    const std::string name = std::filesystem::path(path).stem().string();
    PrintRow(name, stages, objects);
    slowest.push_back({Median(stages.caller_cpu), name});
    all.Add({Median(stages.voxel_grid), Median(stages.support), Median(stages.clusters),
             Median(stages.merge), Median(stages.objects)},
            Median(stages.total), Median(stages.caller_cpu), Median(stages.all_cpu));
    if (digest.is_open())
      digest << name << " " << objects << " " << std::hex << hash << std::dec << "\n";
  }
  PrintRow("median over frames", all, 0);
  std::sort(slowest.rbegin(), slowest.rend());
  std::printf("slowest (caller cpu):");
  for (std::size_t i = 0; i < std::min<std::size_t>(5, slowest.size()); ++i)
    std::printf(" %s %.1f", slowest[i].second.c_str(), slowest[i].first);
  std::printf("\n");
  return 0;
}
