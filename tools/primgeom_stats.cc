// primgeom_stats: PrimGeom on the labelled mOSD objects (box vs cylinder), 1 cm voxels.
// Prints, per label and per configuration (the defaults, the study's settings), the cluster
// count and primitive type distributions and how well the dominant type separates the labels;
// then the time per object of ComputePrimGeom against the stock PCL pipeline
// (NormalEstimation + EuclideanClusterExtraction + SACSegmentation[FromNormals] per model type,
// 200 iterations), with the cluster counts of both.
//
// usage: primgeom_stats [labeled.csv] [--min-cluster N] [--no-pcl]
#include <pcl/console/print.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/primgeom/primgeom.h"
#include "core/search/euclidean_clusters.h"
#include "core/search/kdtree.h"

namespace {

using affordance::core::ComputePrimGeom;
using affordance::core::Points;
using affordance::core::PrimGeomConfig;
using affordance::core::Primitive;
using affordance::core::PrimitiveType;
using affordance::core::PrimitiveTypeName;
using CloudXYZ = pcl::PointCloud<pcl::PointXYZ>;
using Clock = std::chrono::steady_clock;

struct Object {
  std::string file, label;
  CloudXYZ::Ptr cloud;
  Points points;
};

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::vector<Object> Load(const std::string& manifest) {
  std::vector<Object> objects;
  std::ifstream in(manifest);
  const std::string dir = manifest.substr(0, manifest.find_last_of('/') + 1);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    Object o{line.substr(0, comma), line.substr(comma + 1), nullptr, {}};
    CloudXYZ::Ptr raw(new CloudXYZ);
    if (pcl::io::loadPCDFile(dir + o.file, *raw) != 0) continue;
    o.cloud.reset(new CloudXYZ);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(raw);
    grid.setLeafSize(0.01f, 0.01f, 0.01f);
    grid.filter(*o.cloud);
    for (const auto& p : *o.cloud) o.points.push_back(p.getVector3fMap());
    objects.push_back(std::move(o));
  }
  return objects;
}

// The stock PCL pipeline; returns the number of clusters.
int PclPipeline(const CloudXYZ::Ptr& cloud, const PrimGeomConfig& c) {
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setSearchMethod(tree);
  ne.setInputCloud(cloud);
  ne.setKSearch(c.normal_neighbours);
  ne.compute(*normals);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(c.cluster_tolerance_m);
  ec.setMinClusterSize(c.min_cluster_points);
  ec.setMaxClusterSize(c.max_cluster_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.extract(clusters);
  for (const auto& cluster : clusters) {
    pcl::PointIndices::Ptr indices(new pcl::PointIndices(cluster));
    for (int model : {pcl::SACMODEL_PLANE, pcl::SACMODEL_SPHERE}) {
      pcl::SACSegmentation<pcl::PointXYZ> seg;
      seg.setOptimizeCoefficients(true);
      seg.setModelType(model);
      seg.setMethodType(pcl::SAC_RANSAC);
      seg.setMaxIterations(c.ransac_iterations);
      seg.setDistanceThreshold(c.distance_threshold_m);
      seg.setInputCloud(cloud);
      seg.setIndices(indices);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients coefficients;
      seg.segment(inliers, coefficients);
    }
    for (int model : {pcl::SACMODEL_CYLINDER, pcl::SACMODEL_CONE}) {
      pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
      seg.setOptimizeCoefficients(true);
      seg.setModelType(model);
      seg.setMethodType(pcl::SAC_RANSAC);
      seg.setNormalDistanceWeight(c.normal_distance_weight);
      seg.setMaxIterations(c.ransac_iterations);
      seg.setDistanceThreshold(c.distance_threshold_m);
      seg.setInputCloud(cloud);
      seg.setInputNormals(normals);
      seg.setIndices(indices);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients coefficients;
      seg.segment(inliers, coefficients);
    }
  }
  return static_cast<int>(clusters.size());
}

struct Tally {
  std::map<int, int> clusters;          // cluster count -> objects
  std::map<int, int> primitives;        // primitive count -> objects
  std::map<std::string, int> types;     // type -> primitives
  std::map<std::string, int> dominant;  // type of the largest primitive -> objects
  int curved_objects = 0;               // objects with any non-plane primitive
  int objects = 0;
};

std::string Histogram(const std::map<int, int>& h) {
  std::ostringstream out;
  for (const auto& [k, v] : h) out << k << ":" << v << " ";
  return out.str();
}
std::string Histogram(const std::map<std::string, int>& h) {
  std::ostringstream out;
  for (const auto& [k, v] : h) out << k << ":" << v << " ";
  return out.str();
}

void Report(const char* name, const std::vector<Object>& objects, const PrimGeomConfig& config) {
  std::map<std::string, Tally> tallies;
  int correct_dominant = 0, correct_any = 0;
  double seconds = 0;
  for (const Object& o : objects) {
    const auto t0 = Clock::now();
    auto result = ComputePrimGeom(o.points, config);
    seconds += Seconds(t0, Clock::now());
    if (!result.ok()) {
      std::printf("  %s: %s\n", o.file.c_str(), result.status().ToString().c_str());
      continue;
    }
    const affordance::core::KdTree tree(o.points);
    const int clusters = static_cast<int>(
        affordance::core::ExtractEuclideanClusters(
            tree, config.cluster_tolerance_m, config.min_cluster_points, config.max_cluster_points)
            .size());
    Tally& t = tallies[o.label];
    ++t.objects;
    ++t.clusters[clusters];
    ++t.primitives[static_cast<int>(result->size())];
    const Primitive* largest = nullptr;
    bool curved = false;
    for (const Primitive& p : *result) {
      ++t.types[PrimitiveTypeName(p.type)];
      if (!largest || p.inliers > largest->inliers) largest = &p;
      curved |= p.type != PrimitiveType::kPlane;
    }
    t.curved_objects += curved;
    ++t.dominant[largest ? PrimitiveTypeName(largest->type) : "none"];
    const bool is_cylinder = o.label == "cylinder";
    const bool dominant_curved = largest && largest->type != PrimitiveType::kPlane;
    correct_dominant += dominant_curved == is_cylinder;
    correct_any += curved == is_cylinder;
  }
  std::printf("== %s (min_cluster_points %d, max_primitives %d, margin %.2f, checks %d)\n", name,
              config.min_cluster_points, config.max_primitives_per_cluster,
              config.simpler_model_margin, config.reject_implausible_shapes);
  for (const auto& [label, t] : tallies) {
    std::printf("  %-8s n=%d clusters{%s} primitives{%s}\n", label.c_str(), t.objects,
                Histogram(t.clusters).c_str(), Histogram(t.primitives).c_str());
    std::printf("  %-8s types{%s} dominant{%s} objects_with_curved=%d\n", "",
                Histogram(t.types).c_str(), Histogram(t.dominant).c_str(), t.curved_objects);
  }
  const double n = static_cast<double>(objects.size());
  std::printf("  rule 'cylinder iff dominant primitive is curved': %.1f%% correct\n",
              100.0 * correct_dominant / n);
  std::printf("  rule 'cylinder iff any primitive is curved':      %.1f%% correct\n",
              100.0 * correct_any / n);
  std::printf("  ComputePrimGeom: %.2f ms per object\n", 1e3 * seconds / n);
}

}  // namespace

int main(int argc, char** argv) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::string manifest = "/work/shared/data/osd/learn/labeled.csv";
  int min_cluster = -1;
  bool run_pcl = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--min-cluster") && i + 1 < argc) {
      min_cluster = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--no-pcl")) {
      run_pcl = false;
    } else {
      manifest = argv[i];
    }
  }
  const std::vector<Object> objects = Load(manifest);
  if (objects.empty()) {
    std::fprintf(stderr, "no objects loaded from %s\n", manifest.c_str());
    return 1;
  }
  std::size_t total = 0;
  for (const Object& o : objects) total += o.points.size();
  std::printf("%zu objects, %.0f points per object at 1 cm voxels\n", objects.size(),
              static_cast<double>(total) / objects.size());

  PrimGeomConfig defaults;
  PrimGeomConfig study = affordance::core::StudyPrimGeomConfig();
  if (min_cluster > 0) defaults.min_cluster_points = study.min_cluster_points = min_cluster;
  Report("defaults", objects, defaults);
  Report("study", objects, study);
  if (!run_pcl) return 0;

  // Timing against the stock PCL pipeline, same clouds, same cluster settings.
  double ours = 0, pcl_seconds = 0;
  int same_clusters = 0;
  for (const Object& o : objects) {
    auto t0 = Clock::now();
    auto result = ComputePrimGeom(o.points, study);
    ours += Seconds(t0, Clock::now());
    const affordance::core::KdTree tree(o.points);
    const auto clusters = affordance::core::ExtractEuclideanClusters(
        tree, study.cluster_tolerance_m, study.min_cluster_points, study.max_cluster_points);
    t0 = Clock::now();
    const int pcl_clusters = PclPipeline(o.cloud, study);
    pcl_seconds += Seconds(t0, Clock::now());
    same_clusters += pcl_clusters == static_cast<int>(clusters.size()) && result.ok() &&
                     result->size() == clusters.size();
  }
  const double n = static_cast<double>(objects.size());
  std::printf("== timing (study settings, 200 iterations, 4 model types)\n");
  std::printf("  ComputePrimGeom %.2f ms/object, PCL pipeline %.2f ms/object: %.1fx faster\n",
              1e3 * ours / n, 1e3 * pcl_seconds / n, pcl_seconds / ours);
  std::printf("  same cluster count as PCL on %d / %zu objects\n", same_clusters, objects.size());
  return 0;
}
