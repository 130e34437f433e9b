// (b) kdtree_nearest: core KdTree against pcl::KdTreeFLANN, time per nearest query (us) on a real
// mOSD object cloud, queries = the cloud of another object moved onto it (realistic ICP queries).
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#include "core/search/kdtree.h"

namespace affordance::bench {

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

  double ours_sum = 0, pcl_sum = 0;
  const double ours_ms = MedianMs(options.repeats(), [&] {
    ours_sum = 0;
    float d = 0;
    for (const auto& q : queries) {
      ours.Nearest(q, &d);
      ours_sum += d;
    }
  });
  std::vector<int> index(1);
  std::vector<float> squared(1);
  const double pcl_ms = MedianMs(options.repeats(), [&] {
    pcl_sum = 0;
    for (const auto& q : queries) {
      flann.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, index, squared);
      pcl_sum += squared[0];
    }
  });
  const double build_ours_ms = MedianMs(options.repeats(), [&] { core::KdTree t(target); });
  const double build_pcl_ms = MedianMs(options.repeats(), [&] {
    pcl::KdTreeFLANN<pcl::PointXYZ> t;
    t.setInputCloud(cloud);
  });
  CaseResult row;
  row.name = "kdtree_nearest (per query)";
  row.ours_ms = ours_ms / queries.size();
  row.baseline_ms = pcl_ms / queries.size();
  row.extra = {{"ours_us_per_query", 1000.0 * row.ours_ms},
               {"baseline_us_per_query", 1000.0 * row.baseline_ms},
               {"tree_points", target.size()},
               {"queries", queries.size()},
               {"same_answers", std::abs(ours_sum - pcl_sum) <= 1e-6 * (1 + pcl_sum)},
               {"build_ours_ms", build_ours_ms},
               {"build_baseline_ms", build_pcl_ms}};
  results->push_back(row);
}

}  // namespace affordance::bench
