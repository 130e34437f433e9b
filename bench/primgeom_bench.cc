// (d) primgeom_object: core ComputePrimGeom against the study's PCL chain on the same 1 cm
// voxelised mOSD objects: pcl::EuclideanClusterExtraction (2 cm, >= 300 points), then per cluster
// pcl::SACSegmentation (plane, sphere) and pcl::SACSegmentationFromNormals (cylinder, cone),
// RANSAC 200 iterations, 1 cm threshold; the model with most inliers is the cluster's type.
#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>

#include "bench/bench_util.h"
#include "bench/clouds.h"
#ifdef AFFORDANCE_BENCH_HAVE_PRIMGEOM
#include "core/primgeom/primgeom.h"
#endif

namespace affordance::bench {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;
const char* const kTypeNames[] = {"plane", "sphere", "cylinder", "cone"};

// Type index (as core::PrimitiveType) of each cluster's best model.
std::vector<int> PclPrimGeom(const PclCloud::Ptr& cloud, int iterations) {
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setClusterTolerance(0.02);
  extraction.setMinClusterSize(300);
  extraction.setMaxClusterSize(1'000'000);
  extraction.setSearchMethod(tree);
  extraction.setInputCloud(cloud);
  extraction.extract(clusters);
  std::vector<int> types;
  for (const auto& indices : clusters) {
    PclCloud::Ptr cluster(new PclCloud);
    for (int i : indices.indices) cluster->push_back((*cloud)[i]);
    pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
    pcl::search::KdTree<pcl::PointXYZ>::Ptr cluster_tree(new pcl::search::KdTree<pcl::PointXYZ>);
    estimation.setSearchMethod(cluster_tree);
    estimation.setInputCloud(cluster);
    estimation.setKSearch(10);
    estimation.compute(*normals);
    std::size_t best = 0;
    int best_type = -1;
    for (int type = 0; type < 4; ++type) {
      pcl::PointIndices inliers;
      pcl::ModelCoefficients coefficients;
      const int model = type == 0   ? pcl::SACMODEL_PLANE
                        : type == 1 ? pcl::SACMODEL_SPHERE
                        : type == 2 ? pcl::SACMODEL_CYLINDER
                                    : pcl::SACMODEL_CONE;
      if (type < 2) {
        pcl::SACSegmentation<pcl::PointXYZ> seg;
        seg.setOptimizeCoefficients(true);
        seg.setModelType(model);
        seg.setMethodType(pcl::SAC_RANSAC);
        seg.setMaxIterations(iterations);
        seg.setDistanceThreshold(0.01);
        if (type == 1) seg.setRadiusLimits(0, 4.0);
        seg.setInputCloud(cluster);
        seg.segment(inliers, coefficients);
      } else {
        pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
        seg.setOptimizeCoefficients(true);
        seg.setModelType(model);
        seg.setMethodType(pcl::SAC_RANSAC);
        seg.setMaxIterations(iterations);
        seg.setDistanceThreshold(0.01);
        seg.setNormalDistanceWeight(0.1);
        seg.setRadiusLimits(0, 4.0);
        seg.setInputCloud(cluster);
        seg.setInputNormals(normals);
        seg.segment(inliers, coefficients);
      }
      if (inliers.indices.size() > best) {
        best = inliers.indices.size();
        best_type = type;
      }
    }
    types.push_back(best_type);
  }
  return types;
}

nlohmann::json TypeCounts(const std::vector<int>& types) {
  std::map<std::string, int> counts;
  for (int t : types) ++counts[t >= 0 ? kTypeNames[t] : "none"];
  return counts;
}

}  // namespace

void PrimGeomObjectCase(const Options& options, std::vector<CaseResult>* results,
                        std::vector<std::string>* notes) {
#ifndef AFFORDANCE_BENCH_HAVE_PRIMGEOM
  (void)options;
  (void)results;
  (void)TypeCounts;
  (void)PclPrimGeom;
  notes->push_back("primgeom_object: skipped (core/primgeom not implemented yet)");
#else
  const std::string dir = options.data_dir + "/osd/learn/objects/";
  std::vector<std::string> objects{"learn0_obj1", "learn35_obj2", "learn24_obj2", "learn40_obj3"};
  if (options.quick) objects.resize(2);
  for (const std::string& name : objects) {
    const core::Points raw = LoadPcdPoints(dir + name + ".pcd");
    if (raw.empty()) {
      notes->push_back("primgeom_object: skipped " + name + " (absent in " + dir + ")");
      continue;
    }
    const core::Points points = PclVoxelized(raw, 0.01f);
    PclCloud::Ptr cloud(new PclCloud);
    for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    // The study's configuration does what the PCL chain does (one primitive per cluster of >= 300
    // points, Euclidean plane and sphere, most inliers wins): its cluster counts and types are
    // comparable. The product default extracts up to 3 primitives per cluster of >= 100 points
    // and checks their plausibility, more work with a different answer.
    const std::pair<const char*, core::PrimGeomConfig> configs[] = {
        {"primgeom_object_study/", core::StudyPrimGeomConfig()},
        {"primgeom_object_default/", core::PrimGeomConfig()}};
    std::vector<int> pcl_types;
    const double pcl_ms = MedianMs(options.repeats(), [&] {
      pcl_types = PclPrimGeom(cloud, configs[0].second.ransac_iterations);
    });
    for (const auto& [prefix, config] : configs) {
      std::vector<int> ours_types;
      bool ours_ok = true;
      const double ours_ms = MedianMs(options.repeats(), [&] {
        auto primitives = core::ComputePrimGeom(points, config);
        ours_ok = primitives.ok();
        ours_types.clear();
        if (ours_ok)
          for (const auto& p : *primitives) ours_types.push_back(static_cast<int>(p.type));
      });
      CaseResult row;
      row.name = prefix + name;
      row.ours_ms = ours_ms;
      row.baseline_ms = pcl_ms;
      row.extra = {{"points", points.size()},
                   {"ours_ok", ours_ok},
                   {"ours_clusters", ours_types.size()},
                   {"baseline_clusters", pcl_types.size()},
                   {"ours_types", TypeCounts(ours_types)},
                   {"baseline_types", TypeCounts(pcl_types)},
                   {"same_clusters_and_types", TypeCounts(ours_types) == TypeCounts(pcl_types)}};
      results->push_back(row);
    }
  }
#endif
}

void PrimGeomSampleCase(const Options& options, std::vector<CaseResult>* results,
                        std::vector<std::string>* notes) {
#ifndef AFFORDANCE_BENCH_HAVE_PRIMGEOM
  (void)options;
  (void)results;
  notes->push_back("primgeom_sample: skipped (core/primgeom not implemented yet)");
#else
  // Every mOSD object (the first 12 with --quick), the study's configuration against the PCL
  // chain. RANSAC draws decide close calls (a box face is a plane or a huge sphere within a few
  // inliers), so the PCL chain is also run on two shuffled copies of each cloud: the same
  // method with other draws. How often it agrees with itself bounds what "the same types" can
  // mean for any other implementation.
  const std::string dir = options.data_dir + "/osd/learn/objects";
  std::vector<std::string> files = PcdFilesIn(dir);
  if (files.empty()) {
    notes->push_back("primgeom_sample: skipped (no objects in " + dir + ")");
    return;
  }
  if (options.quick && files.size() > 12) files.resize(12);
  const core::PrimGeomConfig config = core::StudyPrimGeomConfig();
  constexpr int kShuffles = 2;
  std::vector<double> ours_all, pcl_all, ratios;
  std::vector<nlohmann::json> per_object;
  int objects = 0, with_clusters = 0, same_as_pcl = 0, failed = 0;
  int pcl_self_same[kShuffles] = {};
  std::mt19937 shuffle_engine(5);
  for (const std::string& file : files) {
    const core::Points raw = LoadPcdPoints(file);
    if (raw.empty()) continue;
    const core::Points points = PclVoxelized(raw, 0.01f);
    PclCloud::Ptr cloud(new PclCloud);
    for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    std::vector<int> pcl_types, ours_types;
    const double pcl_ms = MedianMs(
        options.repeats(), [&] { pcl_types = PclPrimGeom(cloud, config.ransac_iterations); });
    const double ours_ms = MedianMs(options.repeats(), [&] {
      auto primitives = core::ComputePrimGeom(points, config);
      ours_types.clear();
      if (primitives.ok())
        for (const auto& p : *primitives) ours_types.push_back(static_cast<int>(p.type));
      else
        ours_types.push_back(-2);  // never equal to PCL's
    });
    ++objects;
    failed += !ours_types.empty() && ours_types[0] == -2;
    with_clusters += !pcl_types.empty();
    same_as_pcl += TypeCounts(ours_types) == TypeCounts(pcl_types);
    for (int s = 0; s < kShuffles; ++s) {
      PclCloud::Ptr shuffled(new PclCloud(*cloud));
      std::shuffle(shuffled->points.begin(), shuffled->points.end(), shuffle_engine);
      pcl_self_same[s] +=
          TypeCounts(PclPrimGeom(shuffled, config.ransac_iterations)) == TypeCounts(pcl_types);
    }
    ours_all.push_back(ours_ms);
    pcl_all.push_back(pcl_ms);
    ratios.push_back(pcl_ms / ours_ms);
    per_object.push_back({{"object", std::filesystem::path(file).stem().string()},
                          {"points", points.size()},
                          {"ratio", pcl_ms / ours_ms},
                          {"pcl_types", TypeCounts(pcl_types)},
                          {"ours_types", TypeCounts(ours_types)}});
  }
  if (objects == 0) {
    notes->push_back("primgeom_sample: skipped (no readable object in " + dir + ")");
    return;
  }
  std::vector<double> sorted = ratios;
  std::sort(sorted.begin(), sorted.end());
  const int at_10x = static_cast<int>(
      std::count_if(ratios.begin(), ratios.end(), [](double r) { return r >= 10; }));
  std::sort(per_object.begin(), per_object.end(), [](const auto& a, const auto& b) {
    return a["ratio"].template get<double>() < b["ratio"].template get<double>();
  });
  per_object.resize(std::min<std::size_t>(per_object.size(), 5));
  CaseResult row;
  row.name = "primgeom_sample (" + std::to_string(objects) + " objects, median)";
  row.ours_ms = Median(ours_all);
  row.baseline_ms = Median(pcl_all);
  row.extra = {
      {"objects", objects},
      {"objects_with_clusters", with_clusters},
      {"ours_failed", failed},
      {"ratio_median", Median(ratios)},
      {"ratio_min", sorted.front()},
      {"ratio_p10", sorted[sorted.size() / 10]},
      {"objects_at_10x", at_10x},
      {"same_clusters_and_types_as_pcl", same_as_pcl},
      {"pcl_shuffled_same_as_pcl", std::vector<int>(pcl_self_same, pcl_self_same + kShuffles)},
      {"slowest", per_object}};
  results->push_back(row);
#endif
}

}  // namespace affordance::bench
