// (c) voxel_grid: core VoxelDownsample against pcl::VoxelGrid, 1 cm leaf, on full 640x480 mOSD
// frames (finite points only, for both). With the peers built in, Open3D's VoxelDownSample too
// (its grid is anchored at the cloud's minimum, PCL's and ours at the origin: counts differ).
// Every side is timed in interleaved rounds (InterleavedMs): the minimum per side is the figure.
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#ifdef AFFORDANCE_BENCH_HAVE_PREPROCESS
#include "core/preprocess/preprocess.h"
#endif
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
#include "bench/tools/peers.h"
#endif

namespace affordance::bench {

void VoxelGridCase(const Options& options, std::vector<CaseResult>* results,
                   std::vector<std::string>* notes) {
#ifndef AFFORDANCE_BENCH_HAVE_PREPROCESS
  (void)options;
  (void)results;
  notes->push_back("voxel_grid: skipped (core/preprocess not implemented yet)");
#else
  const std::string dir = options.data_dir + "/osd/learn/frames/";
  std::vector<std::string> frames{"learn0", "learn20", "learn40"};
  if (options.quick) frames.resize(1);
  for (const std::string& frame : frames) {
    const core::Points points = LoadPcdPoints(dir + frame + ".pcd");
    if (points.empty()) {
      notes->push_back("voxel_grid: skipped " + frame + " (absent in " + dir + ")");
      continue;
    }
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    std::size_t ours_count = 0, pcl_count = 0;
    // Ours, stock PCL and every peer in interleaved rounds (InterleavedMs): the minimum per side.
    std::vector<std::function<void()> > calls{
        [&] { ours_count = core::VoxelDownsample(points, 0.01f).size(); },
        [&] {
          pcl::VoxelGrid<pcl::PointXYZ> grid;
          grid.setInputCloud(cloud);
          grid.setLeafSize(0.01f, 0.01f, 0.01f);
          pcl::PointCloud<pcl::PointXYZ> out;
          grid.filter(out);
          pcl_count = out.size();
        }};
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
    const std::vector<peers::VoxelPeer> voxel_peers = peers::VoxelPeers(points, 0.01f);
    std::vector<std::size_t> peer_counts(voxel_peers.size(), 0);
    for (std::size_t p = 0; p < voxel_peers.size(); ++p)
      calls.push_back([&, p] { peer_counts[p] = voxel_peers[p].downsample(); });
#endif
    const InterleavedTimes times = InterleavedMs(options.repeats(), calls);
    CaseResult row;
    row.name = "voxel_grid/" + frame;
    row.ours_ms = times.min_ms[0];
    row.baseline_ms = times.min_ms[1];
    row.extra = {{"baseline", "pcl"},
                 {"input_points", points.size()},
                 {"ours_points", ours_count},
                 {"baseline_points", pcl_count},
                 {"ours_median_ms", times.median_ms[0]},
                 {"baseline_median_ms", times.median_ms[1]}};
    results->push_back(row);
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
    for (std::size_t p = 0; p < voxel_peers.size(); ++p) {
      CaseResult peer_row = row;
      peer_row.name = row.name + " vs " + voxel_peers[p].baseline;
      peer_row.baseline_ms = times.min_ms[2 + p];
      peer_row.extra["baseline"] = voxel_peers[p].baseline;
      peer_row.extra["baseline_points"] = peer_counts[p];
      peer_row.extra["baseline_median_ms"] = times.median_ms[2 + p];
      results->push_back(peer_row);
    }
#endif
  }
#endif
}

}  // namespace affordance::bench
