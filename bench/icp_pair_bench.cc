// (a) icp_pair: AlignIcpRobust (the ICP similarity, default IcpConfig) against stock
// pcl::IterativeClosestPoint (default settings, 50 iterations) on 1 cm voxelised pairs of real
// mOSD objects. Both alignments are scored by the same function: mean squared NN distance of all
// source points after the transform (getFitnessScore with unlimited range).
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <filesystem>
#include <utility>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#include "core/registration/icp.h"

namespace affordance::bench {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

PclCloud::Ptr ToPcl(const core::Points& points) {
  PclCloud::Ptr cloud(new PclCloud);
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return cloud;
}

double AlignmentMse(const PclCloud::Ptr& target, const core::Points& source,
                    const Eigen::Matrix4f& T) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(target);
  std::vector<int> index(1);
  std::vector<float> squared(1);
  double sum = 0;
  for (const auto& p : source) {
    const Eigen::Vector3f q = T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>();
    tree.nearestKSearch(pcl::PointXYZ(q.x(), q.y(), q.z()), 1, index, squared);
    sum += squared[0];
  }
  return sum / source.size();
}

}  // namespace

void IcpPairCase(const Options& options, std::vector<CaseResult>* results,
                 std::vector<std::string>* notes) {
  const std::string dir = options.data_dir + "/osd/learn/objects/";
  // query (source) -> instance (target): same-shape and cross-shape pairs.
  std::vector<std::pair<std::string, std::string>> pairs{
      {"learn0_obj2", "learn10_obj1"},  {"learn33_obj2", "learn34_obj1"},
      {"learn7_obj2", "learn36_obj2"},  {"learn11_obj2", "learn13_obj2"},
      {"learn40_obj2", "learn44_obj3"}, {"learn5_obj2", "learn38_obj1"}};
  if (options.quick) pairs.resize(3);
  std::vector<double> ours_all, pcl_all, ratio_all, error_ratio_all;
  for (const auto& [source_name, target_name] : pairs) {
    const core::Points source_raw = LoadPcdPoints(dir + source_name + ".pcd");
    const core::Points target_raw = LoadPcdPoints(dir + target_name + ".pcd");
    if (source_raw.empty() || target_raw.empty()) {
      notes->push_back("icp_pair: skipped " + source_name + "/" + target_name + " (absent in " +
                       dir + ")");
      continue;
    }
    const core::Points source = PclVoxelized(source_raw, 0.01f);
    const core::Points target = PclVoxelized(target_raw, 0.01f);
    const PclCloud::Ptr pcl_source = ToPcl(source), pcl_target = ToPcl(target);

    const core::IcpConfig config;
    core::IcpResult ours;
    const double ours_ms = MedianMs(options.repeats(), [&] {
      const core::KdTree tree(target);  // the tree build is part of our time
      ours = core::AlignIcpRobust(tree, source, config);
    });
    Eigen::Matrix4f pcl_T = Eigen::Matrix4f::Identity();
    const double pcl_ms = MedianMs(options.repeats(), [&] {
      pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
      icp.setMaximumIterations(50);
      icp.setInputSource(pcl_source);
      icp.setInputTarget(pcl_target);
      PclCloud aligned;
      icp.align(aligned);
      pcl_T = icp.getFinalTransformation();
    });
    const double ours_mse = AlignmentMse(pcl_target, source, ours.T_target_source);
    const double pcl_mse = AlignmentMse(pcl_target, source, pcl_T);
    CaseResult row;
    row.name = "icp_pair/" + source_name + "->" + target_name;
    row.ours_ms = ours_ms;
    row.baseline_ms = pcl_ms;
    row.extra = {{"source_points", source.size()},
                 {"target_points", target.size()},
                 {"ours_mse", ours_mse},
                 {"baseline_mse", pcl_mse},
                 {"mse_ratio", pcl_mse > 0 ? ours_mse / pcl_mse : 0.0},
                 {"ours_iterations", ours.iterations},
                 {"ours_reported_mse", ours.mean_squared_error_m2}};
    results->push_back(row);
    ours_all.push_back(ours_ms);
    pcl_all.push_back(pcl_ms);
    ratio_all.push_back(pcl_ms / ours_ms);
    error_ratio_all.push_back(pcl_mse > 0 ? ours_mse / pcl_mse : 0.0);
  }
  if (!ours_all.empty()) {
    CaseResult summary;
    summary.name = "icp_pair (median over pairs)";
    summary.ours_ms = Median(ours_all);
    summary.baseline_ms = Median(pcl_all);
    summary.extra = {
        {"pairs", ours_all.size()},
        {"median_speedup", Median(ratio_all)},
        {"median_mse_ratio", Median(error_ratio_all)},
        {"max_mse_ratio", *std::max_element(error_ratio_all.begin(), error_ratio_all.end())}};
    results->push_back(summary);
  }
}

}  // namespace affordance::bench
