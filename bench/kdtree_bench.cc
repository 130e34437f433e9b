// (b) kdtree_nearest: core KdTree against pcl::KdTreeFLANN, time per nearest query (us) on a real
// mOSD object cloud, queries = the cloud of another object moved onto it (realistic ICP queries).
// kdtree_knn10: the same queries for their 10 nearest (the normal neighbourhood). With the peers
// built in, PCL without OpenMP, nanoflann and Open3D's KDTreeFlann answer the same queries.
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#include "core/search/kdtree.h"
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
#include "bench/tools/peers.h"
#endif

namespace affordance::bench {
namespace {

bool SameSums(double a, double b) { return std::abs(a - b) <= 1e-6 * (1 + std::abs(b)); }

// Sum of squared distances of the k nearest of every query, by our tree (Nearest when k = 1).
double OursSearch(const core::KdTree& tree, const core::Points& queries, int k) {
  double sum = 0;
  if (k == 1) {
    float d = 0;
    for (const auto& q : queries) {
      tree.Nearest(q, &d);
      sum += d;
    }
    return sum;
  }
  std::vector<int> indices;
  std::vector<float> squared;
  for (const auto& q : queries) {
    tree.KNearest(q, k, &indices, &squared);
    for (float d : squared) sum += d;
  }
  return sum;
}

}  // namespace

void KdTreeNearestCase(const Options& options, std::vector<CaseResult>* results,
                       std::vector<std::string>* notes) {
  const std::string dir = options.data_dir + "/osd/learn/objects/";
  const core::Points target = LoadPcdPoints(dir + "learn0_obj1.pcd");
  core::Points queries = LoadPcdPoints(dir + "learn1_obj1.pcd");
  if (target.empty() || queries.empty()) {
    notes->push_back("kdtree_nearest: skipped (learn0_obj1/learn1_obj1 absent in " + dir + ")");
    return;
  }
  // Move the query cloud's centroid onto the target's.
  Eigen::Vector3f ct = Eigen::Vector3f::Zero(), cq = Eigen::Vector3f::Zero();
  for (const auto& p : target) ct += p;
  for (const auto& p : queries) cq += p;
  const Eigen::Vector3f shift = ct / target.size() - cq / queries.size();
  for (auto& p : queries) p += shift;

  const core::KdTree ours(target);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : target) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> flann;
  flann.setInputCloud(cloud);
  const double build_ours_ms = MedianMs(options.repeats(), [&] { core::KdTree t(target); });
  const double build_pcl_ms = MedianMs(options.repeats(), [&] {
    pcl::KdTreeFLANN<pcl::PointXYZ> t;
    t.setInputCloud(cloud);
  });
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
  const std::vector<peers::KnnPeer> knn_peers = peers::KnnPeers(target);
#endif

  for (const int k : {1, 10}) {
    double ours_sum = 0, pcl_sum = 0;
    const double ours_ms =
        MedianMs(options.repeats(), [&] { ours_sum = OursSearch(ours, queries, k); });
    std::vector<int> index(k);
    std::vector<float> squared(k);
    const double pcl_ms = MedianMs(options.repeats(), [&] {
      pcl_sum = 0;
      for (const auto& q : queries) {
        const int found =
            flann.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), k, index, squared);
        for (int i = 0; i < found; ++i) pcl_sum += squared[i];
      }
    });
    const std::string name = k == 1 ? "kdtree_nearest" : "kdtree_knn" + std::to_string(k);
    CaseResult row;
    row.name = name + " (per query)";
    row.ours_ms = ours_ms / queries.size();
    row.baseline_ms = pcl_ms / queries.size();
    row.extra = {{"baseline", "pcl"},
                 {"k", k},
                 {"ours_us_per_query", 1000.0 * row.ours_ms},
                 {"baseline_us_per_query", 1000.0 * row.baseline_ms},
                 {"tree_points", target.size()},
                 {"queries", queries.size()},
                 {"same_answers", SameSums(ours_sum, pcl_sum)},
                 {"build_ours_ms", build_ours_ms},
                 {"build_baseline_ms", build_pcl_ms}};
    results->push_back(row);
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
    for (const peers::KnnPeer& peer : knn_peers) {
      double peer_sum = 0;
      const double peer_ms =
          MedianMs(options.repeats(), [&] { peer_sum = peer.search(queries, k); });
      CaseResult peer_row;
      peer_row.name = name + " (per query) vs " + peer.baseline;
      peer_row.ours_ms = row.ours_ms;
      peer_row.baseline_ms = peer_ms / queries.size();
      peer_row.extra = {{"baseline", peer.baseline},
                        {"k", k},
                        {"ours_us_per_query", 1000.0 * peer_row.ours_ms},
                        {"baseline_us_per_query", 1000.0 * peer_row.baseline_ms},
                        {"queries", queries.size()},
                        {"same_answers", SameSums(ours_sum, peer_sum)},
                        {"build_ours_ms", build_ours_ms},
                        {"build_baseline_ms", MedianMs(options.repeats(), peer.build)}};
      results->push_back(peer_row);
    }
#endif
  }
}

}  // namespace affordance::bench
