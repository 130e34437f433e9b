// affordance_bench [--quick] [--cpu-time] [--json FILE] [--data DIR] [--only NAME] [--max-instances
// N]: every core algorithm beside its PCL baseline, same run, same inputs; medians over repeated
// runs.
// --only runs the cases whose name contains NAME, or any of NAME,NAME2 (icp_pair,
// icp_pair_sample, kdtree, voxel_grid, primgeom, primgeom_sample, classify_growth,
// parallel_classify, kb_scale, shortlist_recall, startup_store, startup_scale, store_backends,
// mesh_render);
// --max-instances skips the knowledge-base sizes above N (classify_growth, kb_scale,
// shortlist_recall, startup_store, startup_scale, store_backends). Prints a table;
// writes JSON
// {"cases":[{"name","baseline","ours_ms","baseline_ms","ratio"(=baseline/ours), ...extra}],
// "notes":[...]}; baseline names the peer: "pcl" (stock), "pcl-noomp", "open3d", "nanoflann",
// "sqlite" (store_backends: PostgreSQL beside the SQLite file).
#include <pcl/console/print.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "bench/bench_util.h"

using affordance::bench::CaseResult;
using affordance::bench::Options;

int main(int argc, char** argv) {
  Options options;
  options.data_dir = AFFORDANCE_SHARED_DATA_DIR;
  std::string json_path;
  bool cpu_time = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--quick") {
      options.quick = true;
    } else if (arg == "--cpu-time") {
      affordance::bench::UseThreadCpuTime(true);
      cpu_time = true;
    } else if (arg == "--json" && i + 1 < argc) {
      json_path = argv[++i];
    } else if (arg == "--data" && i + 1 < argc) {
      options.data_dir = argv[++i];
    } else if (arg == "--only" && i + 1 < argc) {
      options.only = argv[++i];
    } else if (arg == "--max-instances" && i + 1 < argc) {
      options.max_instances = std::stoul(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: %s [--quick] [--cpu-time] [--json FILE] [--data DIR] [--only NAME] "
                   "[--max-instances N]\n",
                   argv[0]);
      return 2;
    }
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);

  std::vector<CaseResult> results;
  std::vector<std::string> notes;
  struct NamedCase {
    const char* name;
    affordance::bench::CaseFn run;
  };
  const NamedCase cases[] = {
      {"icp_pair", affordance::bench::IcpPairCase},
      {"icp_pair_sample", affordance::bench::IcpPairSampleCase},
      {"kdtree", affordance::bench::KdTreeNearestCase},
      {"voxel_grid", affordance::bench::VoxelGridCase},
      {"primgeom", affordance::bench::PrimGeomObjectCase},
      {"primgeom_sample", affordance::bench::PrimGeomSampleCase},
      {"classify_growth", affordance::bench::ClassifyGrowthCase},
      {"parallel_classify", affordance::bench::ParallelClassifyCase},
      {"kb_scale", affordance::bench::KbScaleCase},
      {"shortlist_recall", affordance::bench::ShortlistRecallCase},
      {"mesh_render", affordance::bench::MeshRenderCase},
#ifdef AFFORDANCE_BENCH_HAVE_STORAGE
      {"startup_store", affordance::bench::StartupStoreCase},
      {"store_backends", affordance::bench::StoreBackendsCase},
      {"startup_deferred", affordance::bench::StartupDeferredCase},
      {"startup_scale", affordance::bench::StartupScaleCase},
#endif
#ifdef AFFORDANCE_BENCH_HAVE_ENGINE
      {"engine_backends", affordance::bench::EngineBackendsCase},
#endif
  };
  // --only a,b: the cases whose name contains any of the comma-separated parts.
  auto selected = [&](const std::string& name) {
    std::size_t begin = 0;
    for (;;) {
      const std::size_t end = options.only.find(',', begin);
      if (name.find(options.only.substr(begin, end - begin)) != std::string::npos) return true;
      if (end == std::string::npos) return false;
      begin = end + 1;
    }
  };
  for (const NamedCase& c : cases)
    if (selected(c.name)) c.run(options, &results, &notes);
#ifndef AFFORDANCE_BENCH_HAVE_STORAGE
  if (selected("startup_store"))
    notes.push_back("startup_store: skipped (built without storage: AFFORDANCE_BUILD_SERVER=OFF)");
  if (selected("store_backends"))
    notes.push_back("store_backends: skipped (built without storage: AFFORDANCE_BUILD_SERVER=OFF)");
  if (selected("startup_deferred"))
    notes.push_back(
        "startup_deferred: skipped (built without storage: AFFORDANCE_BUILD_SERVER=OFF)");
#endif
#ifndef AFFORDANCE_BENCH_HAVE_ENGINE
  if (selected("engine_backends"))
    notes.push_back("engine_backends: skipped (built without the engine)");
#endif

  nlohmann::json report{{"quick", options.quick},
                        {"clock", cpu_time ? "thread_cpu" : "wall"},
                        {"cases", nlohmann::json::array()},
                        {"notes", notes}};
  std::printf("%-44s %-10s %12s %12s %9s  %s\n", "case", "baseline", "ours_ms", "baseline_ms",
              "ratio", "extra");
  for (const CaseResult& r : results) {
    const double ratio = r.ours_ms > 0 ? r.baseline_ms / r.ours_ms : 0;
    // Rows name their baseline; a row that does not is against stock PCL.
    const std::string baseline = r.extra.value("baseline", std::string("pcl"));
    nlohmann::json extra = r.extra;
    extra.erase("baseline");
    std::printf("%-44s %-10s %12.4f %12.4f %9.2f  %s\n", r.name.c_str(), baseline.c_str(),
                r.ours_ms, r.baseline_ms, ratio, extra.dump().c_str());
    nlohmann::json row{{"name", r.name},
                       {"baseline", baseline},
                       {"ours_ms", r.ours_ms},
                       {"baseline_ms", r.baseline_ms},
                       {"ratio", ratio}};
    row.update(extra);
    report["cases"].push_back(row);
  }
  for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << report.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}
