#include "core/pipeline/object_isolation.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/pipeline/crop_border.h"
#include "core/scene/plane_ransac.h"
#include "core/search/euclidean_clusters.h"
#include "core/util/quantile.h"

namespace affordance::core {
namespace {

using scene_internal::PlaneFit;
using Indices = std::vector<std::uint32_t>;

// The Euclidean cluster of points[subset] that isolation keeps (config.pick), as indices into
// `points`; empty if there is none.
Indices PickCluster(const Points& points, const Indices& subset, const Point& centre,
                    const IsolationConfig& c) {
  Points part;
  part.reserve(subset.size());
  for (std::uint32_t i : subset) part.push_back(points[i]);
  const auto clusters = EuclideanComponents(part, c.cluster_tolerance_m);
  const Indices* chosen = nullptr;
  float best = std::numeric_limits<float>::infinity();
  const double min_size = c.min_cluster_fraction * static_cast<double>(part.size());
  for (const auto& cluster : clusters) {
    if (c.pick == IsolationPick::kLargest) {
      if (!chosen || cluster.size() > chosen->size()) chosen = &cluster;
      continue;
    }
    if (static_cast<double>(cluster.size()) < min_size) continue;
    float nearest = std::numeric_limits<float>::infinity();
    for (std::uint32_t i : cluster) nearest = std::min(nearest, (part[i] - centre).squaredNorm());
    if (nearest < best || (nearest == best && cluster.size() > chosen->size())) {
      best = nearest;
      chosen = &cluster;
    }
  }
  Indices picked;
  if (chosen == nullptr) return picked;
  picked.reserve(chosen->size());
  for (std::uint32_t i : *chosen) picked.push_back(subset[i]);
  return picked;
}

// The object's pieces of points[subset] once `background` is removed: with keep_interior, the
// pieces the crop's border does not cut (crop_border.h), when there are any; else PickCluster's.
Indices ObjectPieces(const Points& points, const Indices& subset, const Indices& background,
                     const CropBounds& box, const Point& centre, const IsolationConfig& c) {
  if (c.keep_interior) {
    const std::uint8_t cut = FacesReached(points, background, box, c.border_margin_m);
    Indices inside = InteriorPieces(points, subset, box, cut, c.border_margin_m,
                                    c.cluster_tolerance_m, c.min_cluster_fraction);
    if (!inside.empty()) return inside;
  }
  return PickCluster(points, subset, centre, c);
}

// Lower and upper `q` quantiles of `values` (which it reorders).
std::pair<float, float> QuantileRange(std::vector<float>& values, float q) {
  return {Quantile(values, q), Quantile(values, 1.f - q)};
}

// Whether the plane reaches beyond the footprint of `object` (projected onto it; its box along
// its principal axes in the plane, between footprint_quantile quantiles) by surround_margin_m on
// at least `sides_needed` of the footprint's four sides.
bool Surrounds(const Points& points, const PlaneFit& fit, const Indices& object,
               const IsolationConfig& c, int sides_needed) {
  if (object.size() < 3 ||
      static_cast<double>(object.size()) < c.min_object_to_plane * double(fit.inliers.size()))
    return false;
  const Eigen::Vector3f n = fit.plane.normal;
  const Eigen::Vector3f e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  const auto flat = [&](std::uint32_t i) {
    return Eigen::Vector2f(points[i].dot(e1), points[i].dot(e2));
  };
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::uint32_t i : object) mean += flat(i).cast<double>();
  mean /= static_cast<double>(object.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::uint32_t i : object) {
    const Eigen::Vector2d d = flat(i).cast<double>() - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> pca(cov);
  const Eigen::Vector2f a = pca.eigenvectors().col(1).cast<float>();
  const Eigen::Vector2f b(-a.y(), a.x());
  std::vector<float> along_a, along_b;
  for (std::uint32_t i : object) {
    along_a.push_back(flat(i).dot(a));
    along_b.push_back(flat(i).dot(b));
  }
  const auto [a_lo, a_hi] = QuantileRange(along_a, c.footprint_quantile);
  const auto [b_lo, b_hi] = QuantileRange(along_b, c.footprint_quantile);
  std::array<std::size_t, 4> beyond{};
  for (std::uint32_t i : fit.inliers) {
    const float pa = flat(i).dot(a), pb = flat(i).dot(b);
    beyond[0] += pa < a_lo - c.surround_margin_m;
    beyond[1] += pa > a_hi + c.surround_margin_m;
    beyond[2] += pb < b_lo - c.surround_margin_m;
    beyond[3] += pb > b_hi + c.surround_margin_m;
  }
  const auto needed = std::max<std::size_t>(
      3, static_cast<std::size_t>(c.min_side_share * static_cast<double>(fit.inliers.size())));
  const auto sides =
      std::count_if(beyond.begin(), beyond.end(), [&](std::size_t k) { return k >= needed; });
  return sides >= sides_needed;
}

// Whether the plane is background: it surrounds the object it would leave on min_surround_sides
// sides, or (interior_surround_sides > 0) on that many when that object has pieces inside the
// crop's border as the plane cuts it (crop_border.h): the plane runs out of the crop around an
// object that does not, as a table seen from one side does. A face of a clean cut-out reaches
// the same faces of the bounding box as the rest of the object, so it leaves no such piece.
// With the object on the sensor's side of the plane (sensor_side), sensor_side_surround_sides
// are enough: the table seen from one side of a crowded crop, where the object and its
// neighbours hide the rest of it.
bool IsBackground(const Points& points, const PlaneFit& fit, const Indices& off_plane,
                  bool sensor_side, const CropBounds& box, const Point& centre,
                  const IsolationConfig& c) {
  const Indices object = PickCluster(points, off_plane, centre, c);
  if (Surrounds(points, fit, object, c, c.min_surround_sides)) return true;
  if (sensor_side && c.sensor_side_surround_sides > 0 &&
      c.sensor_side_surround_sides < c.min_surround_sides &&
      Surrounds(points, fit, object, c, c.sensor_side_surround_sides))
    return true;
  if (c.interior_surround_sides <= 0 || c.interior_surround_sides >= c.min_surround_sides ||
      !Surrounds(points, fit, object, c, c.interior_surround_sides))
    return false;
  const std::uint8_t cut = FacesReached(points, fit.inliers, box, c.border_margin_m);
  return !InteriorPieces(points, off_plane, box, cut, c.border_margin_m, c.cluster_tolerance_m,
                         c.min_cluster_fraction)
              .empty();
}

}  // namespace

Status IsolationConfig::Validate() const {
  const auto fail = [](const char* key, const char* why) {
    return InvalidArgument(std::string("isolation.") + key + ": " + why);
  };
  if (max_planes < 0) return fail("max_planes", "must be >= 0");
  if (max_background_planes < 0) return fail("max_background_planes", "must be >= 0");
  if (!(plane_distance_m > 0)) return fail("plane_distance_m", "must be positive");
  if (plane_iterations < 1) return fail("plane_iterations", "must be >= 1");
  if (!(min_plane_fraction > 0 && min_plane_fraction <= 1))
    return fail("min_plane_fraction", "must lie in (0, 1]");
  if (!(footprint_quantile >= 0 && footprint_quantile < 0.5f))
    return fail("footprint_quantile", "must lie in [0, 0.5)");
  if (!(surround_margin_m >= 0)) return fail("surround_margin_m", "must be >= 0");
  if (!(min_side_share >= 0 && min_side_share <= 1))
    return fail("min_side_share", "must lie in [0, 1]");
  if (!(min_object_to_plane >= 0)) return fail("min_object_to_plane", "must be >= 0");
  if (min_surround_sides < 1 || min_surround_sides > 4)
    return fail("min_surround_sides", "must lie in [1, 4]");
  if (!(cluster_tolerance_m > 0)) return fail("cluster_tolerance_m", "must be positive");
  if (!(min_cluster_fraction >= 0 && min_cluster_fraction <= 1))
    return fail("min_cluster_fraction", "must lie in [0, 1]");
  if (!(border_margin_m >= 0)) return fail("border_margin_m", "must be >= 0");
  if (sensor_side_surround_sides < 0 || sensor_side_surround_sides > 4)
    return fail("sensor_side_surround_sides", "must lie in [0, 4]");
  if (interior_surround_sides < 0 || interior_surround_sides > 4)
    return fail("interior_surround_sides", "must lie in [0, 4]");
  return surfaces.Validate();
}

StatusOr<IsolatedObject> IsolateObject(const Points& points, const IsolationConfig& config) {
  AFF_RETURN_IF_ERROR(config.Validate());
  if (points.empty()) return InvalidArgument("nothing to isolate: no points");
  IsolatedObject result;
  result.input_points = points.size();
  const CropBounds box = BoundsOf(points);
  const Point centre = 0.5f * (box.lo + box.hi);
  const std::size_t n = points.size();
  const auto min_plane = static_cast<std::size_t>(std::ceil(config.min_plane_fraction * n));

  // 0 = left, 1 = removed (background), 2 = a plane of the object (kept, not refitted).
  std::vector<std::uint8_t> state(n, 0);
  for (int k = 0; k < config.max_planes && result.planes_removed < config.max_background_planes;
       ++k) {
    Indices candidates;
    for (std::uint32_t i = 0; i < n; ++i)
      if (state[i] == 0) candidates.push_back(i);
    if (candidates.size() < std::max<std::size_t>(min_plane, 3)) break;
    scene_internal::PlaneRansacOptions ransac;
    ransac.distance_m = config.plane_distance_m;
    ransac.iterations = config.plane_iterations;
    ransac.seed = config.seed + static_cast<std::uint32_t>(k);
    const auto fit = scene_internal::FitPlaneRansac(points, candidates, ransac);
    if (!fit || fit->inliers.size() < min_plane) break;
    // The object this plane would leave: off the plane on the side most points are, the
    // cluster isolation would keep.
    double signed_sum = 0;
    std::vector<float> distance(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      distance[i] = fit->plane.Distance(points[i]);
      if (state[i] != 1 && std::abs(distance[i]) > config.plane_distance_m)
        signed_sum += distance[i];
    }
    const float side = signed_sum >= 0 ? 1.f : -1.f;
    Indices off_plane;
    for (std::uint32_t i = 0; i < n; ++i)
      if (state[i] != 1 && side * distance[i] > config.plane_distance_m) off_plane.push_back(i);
    // The sensor (the origin) on the object's side of the plane, clear of its inlier band.
    const bool sensor_side = side * fit->plane.offset > config.plane_distance_m;
    if (!IsBackground(points, *fit, off_plane, sensor_side, box, centre, config)) {
      for (std::uint32_t i : fit->inliers) state[i] = 2;
      continue;
    }
    ++result.planes_removed;
    for (std::uint32_t i : fit->inliers) state[i] = 1;
    if (config.drop_beyond_plane) {
      for (std::uint32_t i = 0; i < n; ++i)
        if (side * distance[i] < 0) state[i] = 1;
    }
  }

  Indices left, removed;
  for (std::uint32_t i = 0; i < n; ++i) (state[i] != 1 ? left : removed).push_back(i);
  // Without a background plane nothing joined the object to its surroundings: an object that
  // falls into several clusters (cut by an occluder) stays whole.
  const Indices chosen =
      result.planes_removed > 0 ? ObjectPieces(points, left, removed, box, centre, config) : left;
  if (chosen.size() < config.min_object_points) {
    result.points = points;
    result.fell_back = true;
    return result;
  }
  result.points.reserve(chosen.size());
  for (std::uint32_t i : chosen) result.points.push_back(points[i]);
  return result;
}

}  // namespace affordance::core
