#pragma once
// Preprocessing of Section 5.1: non-finite points removed, VoxelGrid downsampling (centroid per
// voxel, as pcl::VoxelGrid), optional statistical outlier removal and crop box.
#include <cstddef>
#include <optional>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

struct CropBox {
  Eigen::Vector3f min_m = Eigen::Vector3f::Constant(-1.f);
  Eigen::Vector3f max_m = Eigen::Vector3f::Constant(1.f);
};

struct PreprocessConfig {
  float voxel_leaf_m = 0.01f;    // the study's 1 cm; 0 disables downsampling
  bool remove_outliers = false;  // statistical outlier removal (mean k-NN distance)
  int outlier_neighbours = 16;
  float outlier_stddev = 2.0f;         // drop points whose mean distance > mean + stddev * sigma
  std::optional<CropBox> crop;         // keep only points inside
  float max_abs_coordinate_m = 100.f;  // points beyond are treated as invalid readings
  float max_extent_m = 50.f;           // bounding-box diagonal above this is refused
  std::size_t min_points = 10;         // fewer valid points than this is refused
  std::size_t max_points = 5'000'000;
  // InvalidArgument naming the field by its configuration key ("preprocess.voxel_leaf_m: ...").
  Status Validate() const;
};

// Points that are finite and within max_abs_coordinate_m.
Points FinitePoints(const Points& points, float max_abs_coordinate_m);
// One centroid per occupied voxel of edge leaf_m (leaf_m > 0), origin at the floor of the
// minimum corner, like pcl::VoxelGrid. Output order is unspecified.
Points VoxelDownsample(const Points& points, float leaf_m);
// Statistical outlier removal as pcl::StatisticalOutlierRemoval.
Points RemoveStatisticalOutliers(const Points& points, int neighbours, float stddev_multiplier);

// The whole chain. InvalidArgument for clouds that are empty, all invalid, too few points,
// degenerate (all points equal) or too large in extent; ResourceExhausted beyond max_points.
StatusOr<Points> Preprocess(const Cloud& cloud, const PreprocessConfig& config);

}  // namespace affordance::core
