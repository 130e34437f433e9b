#include "core/preprocess/preprocess.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>

#include "core/search/kdtree.h"

namespace affordance::core {
namespace {

struct VoxelSum {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::uint32_t count = 0;
};

std::string Metres(double v) { return std::to_string(v) + " m"; }

}  // namespace

Points FinitePoints(const Points& points, float max_abs_coordinate_m) {
  Points out;
  out.reserve(points.size());
  for (const Point& p : points) {
    if (p.allFinite() && p.cwiseAbs().maxCoeff() <= max_abs_coordinate_m) out.push_back(p);
  }
  return out;
}

Points VoxelDownsample(const Points& points, float leaf_m) {
  if (points.empty() || !(leaf_m > 0)) return points;
  Eigen::Vector3f lo = points.front();
  for (const Point& p : points) lo = lo.cwiseMin(p);
  // Voxel index = floor(p / leaf) - floor(min / leaf), computed exactly as pcl::VoxelGrid does.
  // 21 bits per axis; Preprocess refuses clouds whose extent would overflow them.
  const float inv = 1.f / leaf_m;
  const Eigen::Array3f min_index = (lo * inv).array().floor();
  std::unordered_map<std::uint64_t, VoxelSum> voxels;
  voxels.reserve(points.size() / 4 + 16);
  for (const Point& p : points) {
    const Eigen::Array3f rel = (p * inv).array().floor() - min_index;
    const auto ix = static_cast<std::uint64_t>(std::max(0.f, rel.x()));
    const auto iy = static_cast<std::uint64_t>(std::max(0.f, rel.y()));
    const auto iz = static_cast<std::uint64_t>(std::max(0.f, rel.z()));
    const std::uint64_t key = (ix & 0x1FFFFF) | ((iy & 0x1FFFFF) << 21) | ((iz & 0x1FFFFF) << 42);
    VoxelSum& v = voxels[key];
    v.sum += p.cast<double>();
    ++v.count;
  }
  Points out;
  out.reserve(voxels.size());
  for (const auto& [key, v] : voxels) out.push_back((v.sum / v.count).cast<float>());
  // Deterministic order (hash iteration order is not): sort lexicographically.
  std::sort(out.begin(), out.end(), [](const Point& a, const Point& b) {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
  });
  return out;
}

Points RemoveStatisticalOutliers(const Points& points, int neighbours, float stddev_multiplier) {
  if (points.size() < 3 || neighbours < 1) return points;
  const KdTree tree(points);
  std::vector<float> mean_distance(points.size());
  std::vector<int> idx;
  std::vector<float> d2;
  for (std::size_t i = 0; i < points.size(); ++i) {
    tree.KNearest(points[i], neighbours + 1, &idx, &d2);  // includes the point itself
    double sum = 0;
    for (std::size_t j = 1; j < d2.size(); ++j) sum += std::sqrt(d2[j]);
    mean_distance[i] = d2.size() > 1 ? static_cast<float>(sum / (d2.size() - 1)) : 0.f;
  }
  double mean = 0, sq = 0;
  for (float m : mean_distance) mean += m;
  mean /= mean_distance.size();
  for (float m : mean_distance) sq += (m - mean) * (m - mean);
  const double sigma = std::sqrt(sq / std::max<std::size_t>(1, mean_distance.size() - 1));
  const double threshold = mean + stddev_multiplier * sigma;
  Points out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (mean_distance[i] <= threshold) out.push_back(points[i]);
  return out;
}

StatusOr<Points> Preprocess(const Cloud& cloud, const PreprocessConfig& config) {
  if (cloud.points.empty()) return InvalidArgument("cloud is empty");
  if (cloud.points.size() > config.max_points)
    return ResourceExhausted("cloud has " + std::to_string(cloud.points.size()) +
                             " points, limit is " + std::to_string(config.max_points));
  Points points = FinitePoints(cloud.points, config.max_abs_coordinate_m);
  if (points.empty())
    return InvalidArgument("cloud has no valid points (all non-finite or beyond " +
                           Metres(config.max_abs_coordinate_m) + ")");
  if (config.crop) {
    const CropBox& box = *config.crop;
    points.erase(std::remove_if(points.begin(), points.end(),
                                [&](const Point& p) {
                                  return (p.array() < box.min_m.array()).any() ||
                                         (p.array() > box.max_m.array()).any();
                                }),
                 points.end());
    if (points.empty()) return InvalidArgument("no point inside the crop box");
  }
  Eigen::Vector3f lo = points.front(), hi = lo;
  for (const Point& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const float diagonal = (hi - lo).norm();
  if (diagonal > config.max_extent_m)
    return InvalidArgument("cloud extent " + Metres(diagonal) + " exceeds the limit of " +
                           Metres(config.max_extent_m));
  if (!(diagonal > 1e-6f)) return InvalidArgument("degenerate cloud: all points are equal");
  if (config.voxel_leaf_m > 0) {
    const float cells = (hi - lo).maxCoeff() / config.voxel_leaf_m;
    if (cells > float(1 << 21))  // the voxel index would overflow (cf. pcl::VoxelGrid's warning)
      return InvalidArgument("voxel leaf " + Metres(config.voxel_leaf_m) +
                             " is too small for a cloud extent of " + Metres(diagonal));
    points = VoxelDownsample(points, config.voxel_leaf_m);
  }
  if (config.remove_outliers)
    points = RemoveStatisticalOutliers(points, config.outlier_neighbours, config.outlier_stddev);
  if (points.size() < config.min_points)
    return InvalidArgument("cloud has " + std::to_string(points.size()) +
                           " valid points after preprocessing, at least " +
                           std::to_string(config.min_points) + " are needed");
  return points;
}

Status PreprocessConfig::Validate() const {
  const auto fail = [](const char* key, const char* why) {
    return InvalidArgument(std::string("preprocess.") + key + ": " + why);
  };
  if (!(voxel_leaf_m >= 0)) return fail("voxel_leaf_m", "must be >= 0");
  if (outlier_neighbours < 1) return fail("outlier_neighbours", "must be >= 1");
  if (crop && (crop->min_m.array() >= crop->max_m.array()).any())
    return fail("crop", "min_m must be below max_m on every axis");
  if (!(max_extent_m > 0)) return fail("max_extent_m", "must be positive");
  return Status::Ok();
}

}  // namespace affordance::core
