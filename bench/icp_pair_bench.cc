// (a) icp_pair: AlignIcpRobust (the ICP similarity, default IcpConfig) against stock
// pcl::IterativeClosestPoint (default settings, 50 iterations) on 1 cm voxelised pairs of real
// OSD objects. Both alignments are scored by the same function: mean squared NN distance of all
// source points after the transform (getFitnessScore with unlimited range).
// icp_pair_sample: the same on pairs drawn at random (fixed seed) from every OSD object, so the
// six named pairs are not the only evidence; it reports the spread over the sample.
// With the peers built in (bench/tools), PCL's ICP compiled without OpenMP and Open3D's
// RegistrationICP (point-to-point and point-to-plane) run on the same inputs with stock PCL's
// settings (identity start, every pair within range, 50 iterations), scored by the same function;
// each peer has its rows, `ratio` its time over ours and `mse_ratio` our error over its.
// Ours, stock PCL and every peer are timed in interleaved rounds on the same pair (InterleavedMs):
// a time is the minimum over the rounds, the median is kept beside it (`*_median_ms`,
// `*_by_medians`), so a ratio is not one side's bad moment on a shared machine.
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <utility>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#include "core/registration/icp.h"
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
#include "bench/tools/peers.h"
#endif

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

// One peer's time and error on a pair (stock PCL is the first, "pcl").
// ms is the minimum over the interleaved rounds, median_ms their median.
struct PeerFigures {
  std::string baseline, variant;
  double ms = 0, mse = 0, median_ms = 0;
};

struct PairFigures {
  std::size_t source_points = 0, target_points = 0;
  double ours_ms = 0, pcl_ms = 0, ours_mse = 0, pcl_mse = 0;
  double ours_median_ms = 0, pcl_median_ms = 0;
  int ours_iterations = 0;
  float ours_reported_mse = 0;
  std::vector<PeerFigures> peers;  // the peers beside stock PCL, when built in
  double speedup() const { return pcl_ms / ours_ms; }
  double mse_ratio() const { return pcl_mse > 0 ? ours_mse / pcl_mse : 0.0; }
};

#ifdef AFFORDANCE_BENCH_HAVE_PEERS
// Stock PCL's range is unlimited; the peers get the diagonal of both clouds' bounding box, which
// no pair exceeds (Open3D needs a finite radius).
double Extent(const core::Points& a, const core::Points& b) {
  Eigen::Vector3f lo = a.front(), hi = a.front();
  for (const core::Points* cloud : {&a, &b})
    for (const auto& p : *cloud) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  return 1.01 * (hi - lo).norm();
}
#endif

// Both ICPs (and the peers) on one pair of raw clouds, voxelised to 1 cm; timed side by side by
// InterleavedMs over `rounds` rounds: the minimum per side is the figure, the median is kept.
PairFigures MeasurePair(const core::Points& source_raw, const core::Points& target_raw,
                        int rounds) {
  const core::Points source = PclVoxelized(source_raw, 0.01f);
  const core::Points target = PclVoxelized(target_raw, 0.01f);
  const PclCloud::Ptr pcl_source = ToPcl(source), pcl_target = ToPcl(target);
  PairFigures f;
  f.source_points = source.size();
  f.target_points = target.size();
  const core::IcpConfig config;
  core::IcpResult ours;
  Eigen::Matrix4f pcl_T = Eigen::Matrix4f::Identity();
  std::vector<std::function<void()>> calls{
      [&] {
        const core::KdTree tree(target);  // the tree build (and its normals) is part of our time
        ours = core::AlignIcpRobust(tree, source, config);
      },
      [&] {
        pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
        icp.setMaximumIterations(50);
        icp.setInputSource(pcl_source);
        icp.setInputTarget(pcl_target);
        PclCloud aligned;
        icp.align(aligned);
        pcl_T = icp.getFinalTransformation();
      }};
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
  peers::IcpSettings settings;
  settings.max_correspondence_m = Extent(source, target);
  const std::vector<peers::IcpPeer> icp_peers = peers::IcpPeers(source, target, settings);
  std::vector<Eigen::Matrix4f> peer_T(icp_peers.size(), Eigen::Matrix4f::Identity());
  for (std::size_t i = 0; i < icp_peers.size(); ++i)
    calls.push_back([&, i] { peer_T[i] = icp_peers[i].align(); });
#endif
  const InterleavedTimes times = InterleavedMs(rounds, calls);
  f.ours_ms = times.min_ms[0];
  f.ours_median_ms = times.median_ms[0];
  f.pcl_ms = times.min_ms[1];
  f.pcl_median_ms = times.median_ms[1];
  f.ours_mse = AlignmentMse(pcl_target, source, ours.T_target_source);
  f.pcl_mse = AlignmentMse(pcl_target, source, pcl_T);
  f.ours_iterations = ours.iterations;
  f.ours_reported_mse = ours.mean_squared_error_m2;
#ifdef AFFORDANCE_BENCH_HAVE_PEERS
  for (std::size_t i = 0; i < icp_peers.size(); ++i) {
    PeerFigures p{icp_peers[i].baseline, icp_peers[i].variant};
    p.ms = times.min_ms[2 + i];
    p.median_ms = times.median_ms[2 + i];
    p.mse = AlignmentMse(pcl_target, source, peer_T[i]);
    f.peers.push_back(p);
  }
#endif
  return f;
}

// A pair's row against one peer.
CaseResult PeerRow(const std::string& name, const PairFigures& f, const PeerFigures& peer) {
  CaseResult row;
  row.name = name + " vs " + peer.baseline + " " + peer.variant;
  row.ours_ms = f.ours_ms;
  row.baseline_ms = peer.ms;
  row.extra = {{"baseline", peer.baseline},
               {"variant", peer.variant},
               {"ours_mse", f.ours_mse},
               {"baseline_mse", peer.mse},
               {"mse_ratio", peer.mse > 0 ? f.ours_mse / peer.mse : 0.0},
               {"ours_median_ms", f.ours_median_ms},
               {"baseline_median_ms", peer.median_ms}};
  return row;
}

double Quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * (values.size() - 1) + 0.5)];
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
    const PairFigures f = MeasurePair(source_raw, target_raw, options.repeats());
    CaseResult row;
    row.name = "icp_pair/" + source_name + "->" + target_name;
    row.ours_ms = f.ours_ms;
    row.baseline_ms = f.pcl_ms;
    row.extra = {{"source_points", f.source_points},
                 {"target_points", f.target_points},
                 {"ours_mse", f.ours_mse},
                 {"baseline_mse", f.pcl_mse},
                 {"mse_ratio", f.mse_ratio()},
                 {"ours_iterations", f.ours_iterations},
                 {"ours_reported_mse", f.ours_reported_mse},
                 {"ours_median_ms", f.ours_median_ms},
                 {"baseline_median_ms", f.pcl_median_ms}};
    row.extra["baseline"] = "pcl";
    results->push_back(row);
    for (const PeerFigures& peer : f.peers) results->push_back(PeerRow(row.name, f, peer));
    ours_all.push_back(f.ours_ms);
    pcl_all.push_back(f.pcl_ms);
    ratio_all.push_back(f.speedup());
    error_ratio_all.push_back(f.mse_ratio());
  }
  if (!ours_all.empty()) {
    CaseResult summary;
    summary.name = "icp_pair (median over pairs)";
    summary.ours_ms = Median(ours_all);
    summary.baseline_ms = Median(pcl_all);
    summary.extra = {
        {"pairs", ours_all.size()},
        {"median_speedup", Median(ratio_all)},
        {"min_speedup", *std::min_element(ratio_all.begin(), ratio_all.end())},
        {"median_mse_ratio", Median(error_ratio_all)},
        {"max_mse_ratio", *std::max_element(error_ratio_all.begin(), error_ratio_all.end())}};
    results->push_back(summary);
  }
}

void IcpPairSampleCase(const Options& options, std::vector<CaseResult>* results,
                       std::vector<std::string>* notes) {
  const std::string dir = options.data_dir + "/osd/learn/objects";
  std::vector<std::string> files = PcdFilesIn(dir);
  if (files.size() < 2) {
    notes->push_back("icp_pair_sample: skipped (no OSD objects in " + dir + ")");
    return;
  }
  const int pair_count = options.quick ? 8 : 40;
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<std::size_t> pick(0, files.size() - 1);
  // Per baseline (stock PCL first, then each peer): every pair's figures against it.
  struct Against {
    std::string baseline, variant;
    std::vector<double> ours_ms, baseline_ms, speedups, error_ratios;
    std::vector<double> median_speedups;  // the same from the medians of the rounds
    nlohmann::json misses = nlohmann::json::array();
  };
  std::vector<Against> against;
  for (int k = 0; k < pair_count; ++k) {
    const std::size_t a = pick(rng);
    std::size_t b = pick(rng);
    while (b == a) b = pick(rng);
    const PairFigures f =
        MeasurePair(LoadPcdPoints(files[a]), LoadPcdPoints(files[b]), options.repeats());
    std::vector<PeerFigures> baselines{
        {"pcl", "point_to_point", f.pcl_ms, f.pcl_mse, f.pcl_median_ms}};
    baselines.insert(baselines.end(), f.peers.begin(), f.peers.end());
    if (against.empty())
      for (const PeerFigures& p : baselines) {
        Against to;
        to.baseline = p.baseline;
        to.variant = p.variant;
        against.push_back(to);
      }
    for (std::size_t i = 0; i < baselines.size(); ++i) {
      Against& to = against[i];
      const double speedup = baselines[i].ms / f.ours_ms;
      const double error_ratio = baselines[i].mse > 0 ? f.ours_mse / baselines[i].mse : 0.0;
      to.ours_ms.push_back(f.ours_ms);
      to.baseline_ms.push_back(baselines[i].ms);
      to.speedups.push_back(speedup);
      to.error_ratios.push_back(error_ratio);
      to.median_speedups.push_back(baselines[i].median_ms / f.ours_median_ms);
      // A miss of the goals: 20x stock PCL, 2x a peer, either at error ratio <= 1.05.
      if (speedup < (i == 0 ? 20 : 2) || error_ratio > 1.05)
        to.misses.push_back({{"pair", std::filesystem::path(files[a]).stem().string() + "->" +
                                          std::filesystem::path(files[b]).stem().string()},
                             {"speedup", speedup},
                             {"mse_ratio", error_ratio}});
    }
  }
  for (const Against& to : against) {
    int within_five_percent = 0, at_least_20x = 0, at_least_2x_within = 0;
    int at_least_20x_by_medians = 0, at_least_2x_within_by_medians = 0;
    std::vector<double> matched_speedups;
    for (std::size_t i = 0; i < to.speedups.size(); ++i) {
      if (to.speedups[i] >= 20) ++at_least_20x;
      if (to.median_speedups[i] >= 20) ++at_least_20x_by_medians;
      if (to.error_ratios[i] > 1.05) continue;
      ++within_five_percent;
      matched_speedups.push_back(to.speedups[i]);
      if (to.speedups[i] >= 2) ++at_least_2x_within;
      if (to.median_speedups[i] >= 2) ++at_least_2x_within_by_medians;
    }
    CaseResult row;
    row.name = "icp_pair_sample (" + std::to_string(pair_count) + " random pairs, median)";
    if (to.baseline != "pcl") row.name += " vs " + to.baseline + " " + to.variant;
    row.ours_ms = Median(to.ours_ms);
    row.baseline_ms = Median(to.baseline_ms);
    row.extra = {{"baseline", to.baseline},
                 {"variant", to.variant},
                 {"pairs", pair_count},
                 {"min_speedup", Quantile(to.speedups, 0)},
                 {"p10_speedup", Quantile(to.speedups, 0.1)},
                 {"median_speedup", Quantile(to.speedups, 0.5)},
                 {"pairs_at_least_20x", at_least_20x},
                 {"median_mse_ratio", Quantile(to.error_ratios, 0.5)},
                 {"p90_mse_ratio", Quantile(to.error_ratios, 0.9)},
                 {"max_mse_ratio", Quantile(to.error_ratios, 1)},
                 {"pairs_mse_within_5_percent", within_five_percent},
                 {"pairs_at_least_2x_within_5_percent", at_least_2x_within},
                 {"median_speedup_where_errors_match",
                  matched_speedups.empty() ? 0.0 : Median(matched_speedups)},
                 {"timing", "interleaved rounds, minimum per side"},
                 {"rounds", options.repeats()},
                 {"median_speedup_by_medians", Quantile(to.median_speedups, 0.5)},
                 {"min_speedup_by_medians", Quantile(to.median_speedups, 0)},
                 {"pairs_at_least_20x_by_medians", at_least_20x_by_medians},
                 {"pairs_at_least_2x_within_5_percent_by_medians", at_least_2x_within_by_medians},
                 {"misses", to.misses}};
    results->push_back(row);
  }
}

}  // namespace affordance::bench
