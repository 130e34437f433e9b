// (b) kdtree_nearest: core KdTree against pcl::KdTreeFLANN, time per nearest query (us) on a real
// mOSD object cloud, queries = the cloud of another object moved onto it (realistic ICP queries).
// kdtree_knn10: the same queries for their 10 nearest (the normal neighbourhood). With the peers
// built in, PCL without OpenMP, nanoflann and Open3D's KDTreeFlann answer the same queries.
// Every side is timed in interleaved rounds (InterleavedMs): the minimum per side is the figure.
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
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
  const std::vector<peers::KnnPeer> knn_peers = peers::KnnPeers(target);
#else
  const std::vector<int> knn_peers;  // none
#endif
  // Builds, then each k's searches: ours, stock PCL and every peer in interleaved rounds
  // (InterleavedMs; the minimum per side is the figure, the median is kept).
  std::vector<std::function<void()>> builds{[&] { core::KdTree t(target); },
                                            [&] {
                                              pcl::KdTreeFLANN<pcl::PointXYZ> t;
                                              t.setInputCloud(cloud);
                                            }};
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
  for (const peers::KnnPeer& peer : knn_peers) builds.push_back(peer.build);
#endif
  const InterleavedTimes build_times = InterleavedMs(options.repeats(), builds);

  for (const int k : {1, 10}) {
    double ours_sum = 0, pcl_sum = 0;
    std::vector<double> peer_sums(knn_peers.size(), 0);
    std::vector<int> index(k);
    std::vector<float> squared(k);
    std::vector<std::function<void()>> searches{
        [&] { ours_sum = OursSearch(ours, queries, k); },
        [&] {
          pcl_sum = 0;
          for (const auto& q : queries) {
            const int found =
                flann.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), k, index, squared);
            for (int i = 0; i < found; ++i) pcl_sum += squared[i];
          }
        }};
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
    for (std::size_t p = 0; p < knn_peers.size(); ++p)
      searches.push_back([&, p] { peer_sums[p] = knn_peers[p].search(queries, k); });
#endif
    const InterleavedTimes times = InterleavedMs(options.repeats(), searches);
    const double per_query = 1.0 / static_cast<double>(queries.size());
    const std::string name = k == 1 ? "kdtree_nearest" : "kdtree_knn" + std::to_string(k);
    CaseResult row;
    row.name = name + " (per query)";
    row.ours_ms = times.min_ms[0] * per_query;
    row.baseline_ms = times.min_ms[1] * per_query;
    row.extra = {{"baseline", "pcl"},
                 {"k", k},
                 {"ours_us_per_query", 1000.0 * row.ours_ms},
                 {"baseline_us_per_query", 1000.0 * row.baseline_ms},
                 {"ours_median_us_per_query", 1000.0 * times.median_ms[0] * per_query},
                 {"baseline_median_us_per_query", 1000.0 * times.median_ms[1] * per_query},
                 {"tree_points", target.size()},
                 {"queries", queries.size()},
                 {"same_answers", SameSums(ours_sum, pcl_sum)},
                 {"build_ours_ms", build_times.min_ms[0]},
                 {"build_baseline_ms", build_times.min_ms[1]}};
    results->push_back(row);
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
    for (std::size_t p = 0; p < knn_peers.size(); ++p) {
      CaseResult peer_row;
      peer_row.name = name + " (per query) vs " + knn_peers[p].baseline;
      peer_row.ours_ms = row.ours_ms;
      peer_row.baseline_ms = times.min_ms[2 + p] * per_query;
      peer_row.extra = {
          {"baseline", knn_peers[p].baseline},
          {"k", k},
          {"ours_us_per_query", 1000.0 * peer_row.ours_ms},
          {"baseline_us_per_query", 1000.0 * peer_row.baseline_ms},
          {"ours_median_us_per_query", 1000.0 * times.median_ms[0] * per_query},
          {"baseline_median_us_per_query", 1000.0 * times.median_ms[2 + p] * per_query},
          {"queries", queries.size()},
          {"same_answers", SameSums(ours_sum, peer_sums[p])},
          {"build_ours_ms", build_times.min_ms[0]},
          {"build_baseline_ms", build_times.min_ms[2 + p]}};
      results->push_back(peer_row);
    }
#endif
  }
}

}  // namespace affordance::bench
