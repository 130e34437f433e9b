// ComputePrimGeom (Section 4.2.2): Euclidean clusters -> their normals -> per cluster, RANSAC fits
// of every primitive type, type selection, (optionally) sequential extraction, hull measures.
#include "core/primgeom/primgeom.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/primgeom/convex_hull.h"
#include "core/primgeom/ransac.h"
#include "core/primgeom/shape_model.h"
#include "core/primgeom/shape_stats.h"
#include "core/primgeom/type_selection.h"
#include "core/search/euclidean_clusters.h"
#include "core/search/kdtree.h"
#include "core/search/normals.h"

namespace affordance::core {
namespace {

using primgeom::Candidate;
using primgeom::OrientedPoints;

// The four models as configured, and their purely Euclidean variants (same order, indexed by
// PrimitiveType) which decide what a winner removes in sequential extraction.
struct Models {
  std::vector<std::unique_ptr<primgeom::ShapeModel>> all, euclidean;
  explicit Models(const PrimGeomConfig& c) {
    const float w = c.normal_distance_weight;
    all.push_back(primgeom::MakePlaneModel(c.plane_uses_normals ? w : 0));
    all.push_back(primgeom::MakeSphereModel(c.sphere_uses_normals ? w : 0));
    all.push_back(primgeom::MakeCylinderModel(w));
    all.push_back(primgeom::MakeConeModel(w));
    euclidean.push_back(primgeom::MakePlaneModel(0));
    euclidean.push_back(primgeom::MakeSphereModel(0));
    euclidean.push_back(primgeom::MakeCylinderModel(0));
    euclidean.push_back(primgeom::MakeConeModel(0));
  }
};

Points Gather(const Points& cloud, const std::vector<int>& indices) {
  Points out;
  out.reserve(indices.size());
  for (int i : indices) out.push_back(cloud[i]);
  return out;
}

Primitive MakePrimitive(const Candidate& winner, Points points, const Points& cloud) {
  Primitive p;
  p.type = winner.type;
  p.coefficients = winner.coefficients;
  p.inliers = static_cast<int>(winner.inliers.size());
  const primgeom::HullMeasures hull = primgeom::ConvexHull3D(points);
  p.volume_m3 = hull.volume_m3;
  if (winner.type == PrimitiveType::kPlane) {
    const Point normal(winner.coefficients[0], winner.coefficients[1], winner.coefficients[2]);
    p.area_m2 = primgeom::PlanarHullArea(Gather(cloud, winner.inliers), normal);
  } else {
    p.area_m2 = hull.area_m2;
  }
  const primgeom::ShapeStats stats = primgeom::ComputeShapeStats(points);
  p.centroid = stats.centroid;
  p.extent_m = stats.extent;
  p.points = std::move(points);
  return p;
}

// Primitives of one cluster: one, or several by sequential extraction.
void FitCluster(const OrientedPoints& cloud, const std::vector<int>& cluster, unsigned cluster_seed,
                const Models& models, const PrimGeomConfig& config, std::vector<Primitive>* out) {
  std::vector<int> remaining = cluster;
  for (int round = 0; round < config.max_primitives_per_cluster; ++round) {
    if (round > 0 && static_cast<int>(remaining.size()) < config.min_primitive_points) break;
    primgeom::RansacOptions options;
    options.iterations = config.ransac_iterations;
    options.distance_threshold_m = config.distance_threshold_m;
    options.preview_points = config.ransac_preview_points;
    options.seed = cluster_seed * 31u + static_cast<unsigned>(round);
    std::vector<Candidate> candidates;
    for (const auto& model : models.all) {
      auto fit = primgeom::FitRansac(*model, cloud, remaining, options);
      if (fit) candidates.push_back({model->type(), fit->coefficients, std::move(fit->inliers)});
    }
    const auto chosen = primgeom::SelectCandidate(candidates, cloud.points, remaining, config);
    if (!chosen) break;
    const Candidate& winner = candidates[*chosen];
    if (round > 0 && static_cast<int>(winner.inliers.size()) < config.min_primitive_points) break;
    const bool single = config.max_primitives_per_cluster == 1;
    out->push_back(MakePrimitive(winner, Gather(cloud.points, single ? cluster : winner.inliers),
                                 cloud.points));
    if (round + 1 == config.max_primitives_per_cluster) break;  // nothing left to fit
    // Remove every point on the winner's surface, also those whose noisy normal kept them
    // from being inliers: what remains is off the surface.
    const auto& euclidean = *models.euclidean[static_cast<int>(winner.type)];
    std::vector<int> rest;
    rest.reserve(remaining.size());
    for (int i : remaining) {
      if (!(euclidean.Distance(winner.coefficients, cloud.points[i], cloud.normals[i]) <
            config.distance_threshold_m)) {
        rest.push_back(i);
      }
    }
    remaining.swap(rest);
  }
}

}  // namespace

PrimGeomConfig StudyPrimGeomConfig() {
  PrimGeomConfig c;
  c.cluster_tolerance_m = 0.02f;
  c.min_cluster_points = 300;
  c.max_primitives_per_cluster = 1;
  c.plane_uses_normals = false;
  c.sphere_uses_normals = false;
  c.simpler_model_margin = 0.f;
  c.reject_implausible_shapes = false;
  return c;
}

StatusOr<std::vector<Primitive>> ComputePrimGeom(const Points& points,
                                                 const PrimGeomConfig& config) {
  if (points.empty()) return InvalidArgument("ComputePrimGeom: empty cloud");
  AFF_RETURN_IF_ERROR(config.Validate());
  Points finite;
  finite.reserve(points.size());
  for (const Point& p : points) {
    if (p.allFinite()) finite.push_back(p);
  }
  if (finite.empty()) return InvalidArgument("ComputePrimGeom: no finite point");

  const KdTree tree(std::move(finite));
  const auto clusters = ExtractEuclideanClusters(
      tree, config.cluster_tolerance_m, config.min_cluster_points, config.max_cluster_points);
  // Normals only where a model is fitted: points of clusters too small to keep need none.
  std::vector<int> clustered;
  for (const auto& c : clusters) clustered.insert(clustered.end(), c.begin(), c.end());
  const Points normals = EstimateNormals(tree, config.normal_neighbours, clustered);
  const OrientedPoints cloud{tree.points(), normals};
  const Models models(config);
  std::vector<Primitive> primitives;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    FitCluster(cloud, clusters[i], config.random_seed + 7919u * static_cast<unsigned>(i), models,
               config, &primitives);
  }
  return primitives;
}

Status PrimGeomConfig::Validate() const {
  const auto fail = [](const char* key, const char* why) {
    return InvalidArgument(std::string("primgeom.") + key + ": " + why);
  };
  if (!(cluster_tolerance_m > 0) || !std::isfinite(cluster_tolerance_m))
    return fail("cluster_tolerance_m", "must be positive");
  if (min_cluster_points < 1 || max_cluster_points < min_cluster_points)
    return fail("min_cluster_points", "must be >= 1 and <= max_cluster_points");
  if (max_primitives_per_cluster < 1) return fail("max_primitives_per_cluster", "must be >= 1");
  if (min_primitive_points < 1) return fail("min_primitive_points", "must be >= 1");
  if (ransac_iterations < 1) return fail("ransac_iterations", "must be >= 1");
  if (!(distance_threshold_m > 0)) return fail("distance_threshold_m", "must be positive");
  if (normal_neighbours < 3) return fail("normal_neighbours", "must be >= 3");
  if (!(normal_distance_weight >= 0 && normal_distance_weight <= 1))
    return fail("normal_distance_weight", "must be in [0, 1]");
  return Status::Ok();
}

}  // namespace affordance::core
