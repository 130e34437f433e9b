#include "core/pipeline/large_object_profile.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/util/quantile.h"

namespace affordance::core {
namespace {
constexpr std::size_t kMaxExtentPoints = 4096;
constexpr float kLowQuantile = 0.05f, kHighQuantile = 0.95f;  // as the descriptor's extents
}  // namespace

Status LargeObjectProfile::Validate() const {
  if (!(std::isfinite(min_extent_m) && min_extent_m > 0))
    return InvalidArgument("large_objects.min_extent_m: must be > 0");
  if (!(std::isfinite(voxel_leaf_m) && voxel_leaf_m >= 0))
    return InvalidArgument("large_objects.voxel_leaf_m: must be >= 0");
  if (max_background_planes < 0)
    return InvalidArgument("large_objects.max_background_planes: must be >= 0");
  if (!(crop_box_margin_m >= 0 && crop_box_margin_m <= 1))
    return InvalidArgument("large_objects.crop_box_margin_m: must lie in [0, 1]");
  return Status::Ok();
}

float LargestRobustExtent(const Points& input) {
  std::size_t finite = 0;
  for (const Point& p : input) finite += p.allFinite();
  if (finite < 3) return 0;
  const std::size_t stride = (finite + kMaxExtentPoints - 1) / kMaxExtentPoints;
  Points points;
  points.reserve(finite / stride + 1);
  std::size_t k = 0;
  for (const Point& p : input)
    if (p.allFinite() && k++ % stride == 0) points.push_back(p);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  float largest = 0;
  std::vector<float> projection(points.size());
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d axis = solver.eigenvectors().col(a);
    for (std::size_t i = 0; i < points.size(); ++i)
      projection[i] = static_cast<float>(axis.dot(points[i].cast<double>() - mean));
    const float low = Quantile(projection, kLowQuantile);
    largest = std::max(largest, Quantile(projection, kHighQuantile) - low);
  }
  return largest;
}

bool TakesLargeObjectProfile(const Cloud& cloud, const LargeObjectProfile& profile) {
  return profile.enabled && LargestRobustExtent(cloud.points) >= profile.min_extent_m;
}

}  // namespace affordance::core
