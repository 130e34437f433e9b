#include "tools/scene_baselines.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>
#include <pcl/surface/convex_hull.h>

#include <map>

namespace affordance::tools {
namespace {

using PointT = pcl::PointXYZRGBA;
using CloudT = pcl::PointCloud<PointT>;

// The valid points of the frame (finite, z <= max_depth) with their input indices.
struct ValidPoints {
  CloudT::Ptr cloud{new CloudT};
  std::vector<std::uint32_t> input_index;
};

ValidPoints Valid(const core::Cloud& in, float max_depth) {
  ValidPoints v;
  const bool rgb = in.rgb.size() == in.points.size();
  for (std::uint32_t i = 0; i < in.points.size(); ++i) {
    const core::Point& p = in.points[i];
    if (!p.allFinite() || p.z() > max_depth) continue;
    PointT q;
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
    q.rgba = rgb ? (0xff000000u | in.rgb[i]) : 0xffffffffu;
    v.cloud->push_back(q);
    v.input_index.push_back(i);
  }
  return v;
}

// The shared tabletop cut on voxels: which voxels stand in the support's prism, and the voxel of
// every valid point.
struct TableCut {
  CloudT::Ptr voxels{new CloudT};
  std::vector<int> voxel_of_point;  // per valid point; -1 if none
  std::vector<bool> in_prism;       // per voxel
};

TableCut CutAboveTable(const CloudT::Ptr& valid, const core::SceneConfig& cuts, float leaf) {
  TableCut cut;
  pcl::VoxelGrid<PointT> grid;
  grid.setInputCloud(valid);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setSaveLeafLayout(true);
  grid.filter(*cut.voxels);
  cut.voxel_of_point.resize(valid->size());
  for (std::size_t i = 0; i < valid->size(); ++i) {
    cut.voxel_of_point[i] = grid.getCentroidIndex((*valid)[i]);
  }
  cut.in_prism.assign(cut.voxels->size(), false);

  pcl::ModelCoefficients::Ptr plane(new pcl::ModelCoefficients);
  pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
  pcl::SACSegmentation<PointT> sac;
  sac.setOptimizeCoefficients(true);
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(cuts.plane_distance_m);
  sac.setMaxIterations(cuts.plane_iterations);
  sac.setInputCloud(cut.voxels);
  sac.segment(*inliers, *plane);
  if (inliers->indices.size() < 3) {  // no support: everything valid is kept, as ours does
    cut.in_prism.assign(cut.voxels->size(), true);
    return cut;
  }
  CloudT::Ptr projected(new CloudT), hull(new CloudT);
  pcl::ProjectInliers<PointT> project;
  project.setModelType(pcl::SACMODEL_PLANE);
  project.setInputCloud(cut.voxels);
  project.setIndices(inliers);
  project.setModelCoefficients(plane);
  project.filter(*projected);
  pcl::ConvexHull<PointT> chull;
  chull.setInputCloud(projected);
  chull.setDimension(2);
  chull.reconstruct(*hull);
  pcl::ExtractPolygonalPrismData<PointT> prism;
  prism.setInputCloud(cut.voxels);
  prism.setInputPlanarHull(hull);
  // The prism keeps (min, max]; SegmentScene keeps min_height < h <= max_height.
  prism.setHeightLimits(cuts.min_height_m, cuts.max_height_m);
  pcl::PointIndices above;
  prism.segment(above);
  for (int v : above.indices) cut.in_prism[static_cast<std::size_t>(v)] = true;
  return cut;
}

// Segments (input indices) from a label per valid point (0 = none), dropping the segments
// outside the object size limits.
Segments FromLabels(const std::vector<std::uint32_t>& label_of_valid,
                    const std::vector<std::uint32_t>& input_index, const core::SceneConfig& cuts) {
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_label;
  for (std::size_t i = 0; i < label_of_valid.size(); ++i) {
    if (label_of_valid[i] != 0) by_label[label_of_valid[i]].push_back(input_index[i]);
  }
  Segments segments;
  for (auto& [label, indices] : by_label) {
    const auto n = static_cast<long>(indices.size());
    if (n >= cuts.min_object_points && n <= cuts.max_object_points) {
      segments.push_back(std::move(indices));
    }
  }
  return segments;
}

}  // namespace

Segments PclTabletop(const core::Cloud& cloud, const core::SceneConfig& cuts,
                     const TabletopOptions& options) {
  const ValidPoints valid = Valid(cloud, cuts.max_depth_m);
  if (valid.cloud->empty()) return {};
  const TableCut cut = CutAboveTable(valid.cloud, cuts, options.voxel_size);
  pcl::IndicesPtr objects(new pcl::Indices);
  for (std::size_t v = 0; v < cut.in_prism.size(); ++v) {
    if (cut.in_prism[v]) objects->push_back(static_cast<int>(v));
  }
  std::vector<pcl::PointIndices> clusters;
  pcl::search::KdTree<PointT>::Ptr tree(new pcl::search::KdTree<PointT>);
  pcl::EuclideanClusterExtraction<PointT> ec;
  ec.setClusterTolerance(options.tolerance);
  ec.setMinClusterSize(1);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(cut.voxels);
  ec.setIndices(objects);
  ec.extract(clusters);
  std::vector<std::uint32_t> voxel_label(cut.voxels->size(), 0);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (int v : clusters[c].indices) voxel_label[static_cast<std::size_t>(v)] = c + 1;
  }
  std::vector<std::uint32_t> label(valid.cloud->size(), 0);
  for (std::size_t i = 0; i < label.size(); ++i) {
    const int v = cut.voxel_of_point[i];
    if (v >= 0) label[i] = voxel_label[static_cast<std::size_t>(v)];
  }
  return FromLabels(label, valid.input_index, cuts);
}

Segments PclLccp(const core::Cloud& cloud, const core::SceneConfig& cuts, const LccpOptions& o) {
  const ValidPoints valid = Valid(cloud, cuts.max_depth_m);
  if (valid.cloud->empty()) return {};
  const TableCut cut = CutAboveTable(valid.cloud, cuts, o.cut_voxel_size);
  CloudT::Ptr kept(new CloudT);
  std::vector<std::uint32_t> kept_index;  // input index of every kept point
  for (std::size_t i = 0; i < valid.cloud->size(); ++i) {
    const int v = cut.voxel_of_point[i];
    if (v >= 0 && cut.in_prism[static_cast<std::size_t>(v)]) {
      kept->push_back((*valid.cloud)[i]);
      kept_index.push_back(valid.input_index[i]);
    }
  }
  if (kept->empty()) return {};
  pcl::SupervoxelClustering<PointT> super(o.voxel_resolution, o.seed_resolution);
  super.setUseSingleCameraTransform(false);
  super.setInputCloud(kept);
  super.setColorImportance(o.colour_importance);
  super.setSpatialImportance(o.spatial_importance);
  super.setNormalImportance(o.normal_importance);
  std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr> supervoxels;
  super.extract(supervoxels);
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  super.getSupervoxelAdjacency(adjacency);
  pcl::LCCPSegmentation<PointT> lccp;
  lccp.setConcavityToleranceThreshold(o.concavity_tolerance_deg);
  lccp.setSanityCheck(o.sanity_criterion);
  lccp.setSmoothnessCheck(true, o.voxel_resolution, o.seed_resolution, o.smoothness_threshold);
  lccp.setKFactor(o.extended_convexity ? 1 : 0);
  lccp.setInputSupervoxels(supervoxels, adjacency);
  lccp.setMinSegmentSize(o.min_segment_size);
  lccp.segment();
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = super.getLabeledCloud();
  lccp.relabelCloud(*labelled);
  std::vector<std::uint32_t> label(kept->size(), 0);
  for (std::size_t i = 0; i < label.size() && i < labelled->size(); ++i) {
    label[i] = (*labelled)[i].label;
  }
  return FromLabels(label, kept_index, cuts);
}

}  // namespace affordance::tools
