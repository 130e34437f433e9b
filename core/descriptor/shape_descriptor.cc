#include "core/descriptor/shape_descriptor.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/descriptor/descriptor_layout.h"
#include "core/geometry/local_surface.h"
#include "core/search/kdtree.h"
#include "core/util/quantile.h"

namespace affordance::core {
namespace {

using namespace descriptor_layout;
constexpr int kMaxPoints = 1500;  // subsample for speed; the histograms are distributions
constexpr int kNormalNeighbours = 12;

void AddToHistogram(std::vector<float>& h, int begin, int end, float value01) {
  const int bins = end - begin;
  const int bin = std::clamp(static_cast<int>(value01 * bins), 0, bins - 1);
  h[begin + bin] += 1.f;
}

void Normalise(std::vector<float>& h, int begin, int end) {
  float sum = 0;
  for (int i = begin; i < end; ++i) sum += h[i];
  if (sum > 0)
    for (int i = begin; i < end; ++i) h[i] /= sum;
}

}  // namespace

std::vector<float> ComputeShapeDescriptor(const Points& input, const DescriptorConfig& config) {
  if (input.size() < 3) return {};
  // Deterministic stride subsample.
  Points points;
  const std::size_t stride = (input.size() + kMaxPoints - 1) / kMaxPoints;
  for (std::size_t i = 0; i < input.size(); i += stride) points.push_back(input[i]);
  const std::size_t n = points.size();

  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point& p : points) mean += p.cast<double>();
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  const Eigen::Matrix3f axes = solver.eigenvectors().cast<float>();  // columns, ascending

  std::vector<float> d(kDescriptorLength, 0.f);
  float extents[3];
  std::vector<float> projection(n);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3f axis = axes.col(2 - a);  // descending extent
    for (std::size_t i = 0; i < n; ++i) projection[i] = axis.dot(points[i] - mean.cast<float>());
    extents[a] = Quantile(projection, 0.95f) - Quantile(projection, 0.05f);
    if (config.absolute_size) d[kScaleBegin + a] = std::log(std::max(extents[a], 1e-3f));
  }
  const float max_extent = std::max(extents[0] / 0.9f, 1e-3f);

  const KdTree tree(points);
  const std::vector<LocalSurface> surfaces = EstimateLocalSurfaces(tree, points, kNormalNeighbours);
  const Eigen::Vector3f least_axis = axes.col(0);
  for (const LocalSurface& s : surfaces) {
    AddToHistogram(d, kVariationBegin, kVariationEnd, s.surface_variation * 3.f);
    AddToHistogram(d, kAxisBegin, kAxisEnd, std::abs(s.normal.dot(least_axis)));
  }

  std::mt19937 rng(config.random_seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (int s = 0; s < config.pair_samples; ++s) {
    const std::size_t i = pick(rng), j = pick(rng);
    if (i == j) continue;
    AddToHistogram(d, kD2Begin, kD2End, (points[i] - points[j]).norm() / max_extent);
    AddToHistogram(d, kNormalPairBegin, kNormalPairEnd,
                   std::abs(surfaces[i].normal.dot(surfaces[j].normal)));
  }
  Normalise(d, kD2Begin, kD2End);
  Normalise(d, kNormalPairBegin, kNormalPairEnd);
  Normalise(d, kVariationBegin, kVariationEnd);
  Normalise(d, kAxisBegin, kAxisEnd);
  return d;
}

namespace {

// L1 over components [begin, end) of two descriptors of the layout's length.
float BlockL1(const std::vector<float>& a, const std::vector<float>& b, int begin, int end) {
  float s = 0;
  for (int i = begin; i < end; ++i) s += std::abs(a[i] - b[i]);
  return s;
}

bool Comparable(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && a.size() == static_cast<std::size_t>(kDescriptorLength);
}

}  // namespace

float SurfaceDescriptorDistance(const std::vector<float>& a, const std::vector<float>& b) {
  if (!Comparable(a, b)) return std::numeric_limits<float>::infinity();
  return WeightedSurfaceDistance(BlockL1(a, b, kNormalPairBegin, kNormalPairEnd),
                                 BlockL1(a, b, kVariationBegin, kVariationEnd));
}

float DescriptorDistance(const std::vector<float>& a, const std::vector<float>& b) {
  if (!Comparable(a, b)) return std::numeric_limits<float>::infinity();
  auto l1 = [&](int begin, int end) { return BlockL1(a, b, begin, end); };
  return WeightedDistance(l1(kScaleBegin, kScaleEnd), l1(kD2Begin, kD2End),
                          l1(kNormalPairBegin, kNormalPairEnd), l1(kVariationBegin, kVariationEnd),
                          l1(kAxisBegin, kAxisEnd));
}

Status DescriptorConfig::Validate() const {
  if (pair_samples < 1) return InvalidArgument("descriptor.pair_samples: must be >= 1");
  return Status::Ok();
}

}  // namespace affordance::core
