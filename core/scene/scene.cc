#include "core/scene/scene.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/scene/containment_merge.h"
#include "core/scene/convex_segments.h"
#include "core/scene/depth_edges.h"
#include "core/scene/image_reprojection.h"
#include "core/scene/occlusion_merge.h"
#include "core/scene/plane_ransac.h"
#include "core/scene/rim_merge.h"
#include "core/scene/scene_threads.h"
#include "core/scene/support_contact.h"
#include "core/scene/support_hull.h"
#include "core/scene/voxel_grid.h"
#include "core/search/euclidean_clusters.h"
#include "core/util/lap_clock.h"
#include "core/util/sort_indices.h"

namespace affordance::core {
namespace {

using scene_internal::PlaneFit;
using scene_internal::VoxelGrid;

// Support plane: the largest of up to max_plane_candidates RANSAC planes that satisfies the
// up_hint (any, without a hint). Normal oriented to the sensor (origin) side.
std::optional<PlaneFit> FindSupport(const Points& centroids, const SceneConfig& c) {
  std::vector<std::uint32_t> remaining(centroids.size());
  for (std::uint32_t i = 0; i < remaining.size(); ++i) remaining[i] = i;
  const auto min_inliers =
      static_cast<std::size_t>(std::ceil(c.min_plane_fraction * centroids.size()));
  const bool hinted = c.up_hint.norm() > 0;
  const float min_cos = std::cos(c.max_support_tilt_deg * static_cast<float>(M_PI) / 180.0f);
  scene_internal::PlaneRansacOptions options;
  options.distance_m = c.plane_distance_m;
  options.iterations = c.plane_iterations;
  options.seed = c.seed;
  for (int k = 0; k < c.max_plane_candidates; ++k) {
    std::optional<PlaneFit> fit = scene_internal::FitPlaneRansac(centroids, remaining, options);
    if (!fit || fit->inliers.size() < std::max<std::size_t>(min_inliers, 3)) return std::nullopt;
    if (fit->plane.offset < 0) {  // the sensor at the origin is on the positive side
      fit->plane.normal = -fit->plane.normal;
      fit->plane.offset = -fit->plane.offset;
    }
    if (!hinted || fit->plane.normal.dot(c.up_hint.normalized()) >= min_cos) return fit;
    std::vector<bool> is_inlier(centroids.size(), false);
    for (std::uint32_t i : fit->inliers) is_inlier[i] = true;
    remaining.erase(std::remove_if(remaining.begin(), remaining.end(),
                                   [&](std::uint32_t i) { return is_inlier[i]; }),
                    remaining.end());
    options.seed += 1;
  }
  return std::nullopt;
}

// Moves every segment into the segment its group names (group[s] == s: s stays).
void MergeGroups(const std::vector<std::uint32_t>& group,
                 std::vector<std::vector<std::uint32_t>>* segments) {
  for (std::size_t s = 0; s < segments->size(); ++s) {
    if (group[s] == s) continue;
    auto& target = (*segments)[group[s]];
    target.insert(target.end(), (*segments)[s].begin(), (*segments)[s].end());
    (*segments)[s].clear();
  }
}

}  // namespace

OrientedBox FitOrientedBox(const Points& points, const std::vector<std::uint32_t>& indices,
                           Eigen::Vector3f* centroid) {
  OrientedBox box;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : indices) mean += points[i].cast<double>();
  if (!indices.empty()) mean /= static_cast<double>(indices.size());
  if (centroid != nullptr) *centroid = mean.cast<float>();
  if (indices.empty()) return box;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : indices) {
    const Eigen::Vector3d d = points[i].cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();
  if (solver.info() == Eigen::Success) {
    // Eigen sorts eigenvalues ascending: major axis first means reversed columns.
    for (int c = 0; c < 3; ++c) axes.col(c) = solver.eigenvectors().col(2 - c).cast<float>();
    axes.col(2) = axes.col(0).cross(axes.col(1));  // right-handed
  }
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (std::uint32_t i : indices) {
    const Eigen::Vector3f local = axes.transpose() * (points[i] - mean.cast<float>());
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  box.axes = axes;
  box.extents = hi - lo;
  box.centre = mean.cast<float>() + axes * (0.5f * (lo + hi));
  return box;
}

StatusOr<SceneSegmentation> SegmentScene(const Cloud& cloud, const SceneConfig& config) {
  AFF_RETURN_IF_ERROR(config.Validate());
  if (cloud.organized() && cloud.points.size() != std::size_t{cloud.width} * cloud.height) {
    return InvalidArgument("organized cloud holds " + std::to_string(cloud.points.size()) +
                           " points for " + std::to_string(cloud.width) + "x" +
                           std::to_string(cloud.height));
  }
  if (cloud.points.size() > 0xffffffffu) return ResourceExhausted("cloud too large");
  LapClock clock;
  if (!cloud.organized() && config.reproject_unorganized) {
    if (const auto frame = scene_internal::ReprojectToImage(cloud)) {
      const double reprojection_ms = clock.Lap();
      AFF_ASSIGN_OR_RETURN(SceneSegmentation result, SegmentScene(frame->image, config));
      for (SceneObject& object : result.objects) {  // pixels -> the caller's indices
        for (std::uint32_t& i : object.indices) i = frame->source[i];
        std::sort(object.indices.begin(), object.indices.end());
      }
      result.profile.voxel_grid_ms += reprojection_ms;
      return result;
    }
  }
  const Points& points = cloud.points;
  std::vector<std::uint32_t> valid;
  valid.reserve(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite() && points[i].z() <= config.max_depth_m) valid.push_back(i);
  }
  if (valid.empty()) return InvalidArgument("cloud has no finite point within max_depth_m");

  AFF_ASSIGN_OR_RETURN(const VoxelGrid grid,
                       scene_internal::BuildVoxelGrid(points, valid, config.voxel_size_m));
  const std::size_t voxels = grid.centroids.size();

  SceneSegmentation result;
  result.profile.voxel_grid_ms = clock.Lap();
  std::vector<char> keep(voxels, 1);  // written from both threads: not a vector<bool>
  std::optional<PlaneFit> support = FindSupport(grid.centroids, config);
  if (support) {
    result.has_support = true;
    result.support.normal = support->plane.normal;
    result.support.offset = support->plane.offset;
    for (std::uint32_t v : support->inliers) {
      result.support.inlier_points += grid.offsets[v + 1] - grid.offsets[v];
    }
    const scene_internal::SupportHull hull(grid.centroids, support->inliers, support->plane.normal);
    scene_internal::ForBlocks(voxels, 4096, [&](std::size_t begin, std::size_t end) {
      for (std::size_t v = begin; v < end; ++v) {
        const float h = support->plane.Distance(grid.centroids[v]);
        keep[v] = h > config.min_height_m && h <= config.max_height_m &&
                  (!config.restrict_to_support_hull ||
                   hull.Contains(grid.centroids[v], config.hull_margin_m));
      }
    });
  }

  Points kept;
  std::vector<std::uint32_t> kept_voxel;
  for (std::uint32_t v = 0; v < voxels; ++v) {
    if (keep[v]) {
      kept.push_back(grid.centroids[v]);
      kept_voxel.push_back(v);
    }
  }
  result.profile.support_ms = clock.Lap();
  std::vector<Eigen::Vector3f> colour;  // mean RGB per kept voxel
  const bool use_colour = (config.max_colour_distance > 0 ||
                           (config.split_concave && config.junction_colour_distance > 0)) &&
                          cloud.rgb.size() == points.size();
  if (use_colour) {
    colour.reserve(kept_voxel.size());
    for (std::uint32_t v : kept_voxel) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (std::uint32_t m = grid.offsets[v]; m < grid.offsets[v + 1]; ++m) {
        const std::uint32_t c = cloud.rgb[grid.members[m]];
        sum += Eigen::Vector3f(static_cast<float>((c >> 16) & 0xff),
                               static_cast<float>((c >> 8) & 0xff), static_cast<float>(c & 0xff));
      }
      colour.push_back(sum / static_cast<float>(grid.offsets[v + 1] - grid.offsets[v]));
    }
  }
  const float max_colour_sq = config.max_colour_distance * config.max_colour_distance;
  LinkPredicate linkable;
  if (use_colour && config.max_colour_distance > 0) {
    linkable = [&](std::uint32_t a, std::uint32_t b) {
      return (colour[a] - colour[b]).squaredNorm() <= max_colour_sq;
    };
  }
  std::vector<std::vector<std::uint32_t>> clusters;
  if (config.split_concave) {
    scene_internal::ConvexSegmentOptions options;
    options.neighbour_radius_m = config.cluster_tolerance_m;
    options.normal_radius_m = config.normal_radius_m;
    options.smooth_angle_deg = config.smooth_angle_deg;
    options.curvature_threshold = config.curvature_threshold;
    options.concave_angle_deg = config.concave_angle_deg;
    options.strip_hops = config.junction_strip_hops;
    options.min_segment_voxels = config.min_segment_voxels;
    options.junction_colour_distance = config.junction_colour_distance;
    options.colour_cut_convex_deg = config.junction_colour_convex_deg;
    options.absorb_by_colour = config.absorb_by_colour;
    std::vector<Eigen::Vector3f> junction_colour = colour;
    if (config.junction_chromaticity) {  // shading-invariant: 255 * rgb / (r + g + b)
      for (Eigen::Vector3f& c : junction_colour) c *= 255.0f / std::max(c.sum(), 30.0f);
    }
    std::optional<scene_internal::DepthEdges> edges;
    LinkPredicate linked_in_depth;
    if (config.depth_edge_sigmas > 0 && cloud.organized()) {
      std::vector<std::uint32_t> pixel_voxel(points.size(), scene_internal::DepthEdges::kNoVoxel);
      for (std::uint32_t k = 0; k < kept_voxel.size(); ++k) {
        const std::uint32_t v = kept_voxel[k];
        for (std::uint32_t m = grid.offsets[v]; m < grid.offsets[v + 1]; ++m)
          pixel_voxel[grid.members[m]] = k;
      }
      scene_internal::DepthEdgeOptions edge_options;
      edge_options.sigmas = config.depth_edge_sigmas;
      edge_options.jump_fraction = config.depth_edge_fraction;
      edges.emplace(cloud, pixel_voxel, kept.size(), edge_options);
      linked_in_depth = [&](std::uint32_t a, std::uint32_t b) { return !edges->Separated(a, b); };
    }
    clusters = scene_internal::ConvexSegments(kept, Eigen::Vector3f::Zero(), options,
                                              junction_colour, linked_in_depth);
  } else {
    clusters = EuclideanComponents(kept, config.cluster_tolerance_m, linkable);
  }
  std::vector<std::vector<std::uint32_t>> segments;  // input indices per cluster
  segments.reserve(clusters.size());
  for (const auto& cluster : clusters) {
    std::vector<std::uint32_t> indices;
    for (std::uint32_t k : cluster) {
      const std::uint32_t v = kept_voxel[k];
      indices.insert(indices.end(), grid.members.begin() + grid.offsets[v],
                     grid.members.begin() + grid.offsets[v + 1]);
    }
    segments.push_back(std::move(indices));
  }
  result.profile.clusters_ms = clock.Lap();
  if (config.merge_occluded && cloud.organized()) {
    scene_internal::OcclusionMergeOptions options;
    options.occluder_margin_m = config.occluder_margin_m;
    options.depth_step_m = config.occlusion_depth_step_m;
    options.depth_slope = config.occlusion_depth_slope;
    options.max_gap_pixels = config.occlusion_max_gap_pixels;
    options.min_votes = config.occlusion_min_votes;
    options.max_bend_deg = config.occlusion_max_bend_deg;
    LinkPredicate kept_apart;
    std::optional<scene_internal::SupportContacts> contacts;
    if (result.has_support && config.occlusion_support_tolerance_m > 0) {
      contacts.emplace(points, segments, result.support, config.occlusion_support_tolerance_m);
      kept_apart = [&](std::uint32_t a, std::uint32_t b) { return contacts->InContact(a, b); };
    }
    MergeGroups(scene_internal::OcclusionGroups(cloud, segments, options, kept_apart), &segments);
  }
  if (config.merge_contained && result.has_support) {
    scene_internal::ContainmentMergeOptions options;
    options.fraction = config.containment_fraction;
    options.margin_m = config.containment_margin_m;
    options.support_tolerance_m = config.containment_support_tolerance_m;
    options.max_inner_bulge = config.containment_max_bulge;
    MergeGroups(scene_internal::ContainmentGroups(points, segments, result.support, options),
                &segments);
  }
  if (config.merge_rims && result.has_support) {
    scene_internal::RimMergeOptions options;
    options.min_coverage_deg = config.rim_min_coverage_deg;
    MergeGroups(scene_internal::RimGroups(points, segments, result.support, options), &segments);
  }
  result.profile.merge_ms = clock.Lap();
  // Each object's order and box on both cores, gathered in the segments' order.
  std::vector<std::optional<SceneObject>> found(segments.size());
  ParallelFor(segments.size(), scene_internal::kSceneThreads, [&](std::size_t s) {
    const auto n = static_cast<long>(segments[s].size());
    if (n == 0 || n < config.min_object_points || n > config.max_object_points) return;
    SceneObject& object = found[s].emplace();
    object.indices = std::move(segments[s]);
    SortIndices(&object.indices, points.size());
    object.box = FitOrientedBox(points, object.indices, &object.centroid);
  });
  for (std::optional<SceneObject>& object : found) {
    if (object) result.objects.push_back(std::move(*object));
  }
  std::stable_sort(result.objects.begin(), result.objects.end(),
                   [](const SceneObject& a, const SceneObject& b) {
                     return a.indices.size() > b.indices.size();
                   });
  result.profile.objects_ms = clock.Lap();
  return result;
}

StatusOr<std::vector<SceneObject>> ExtractObjects(const Cloud& cloud, const SceneConfig& config) {
  AFF_ASSIGN_OR_RETURN(SceneSegmentation scene, SegmentScene(cloud, config));
  return std::move(scene.objects);
}

Status SceneConfig::Validate() const {
  const auto fail = [](const char* key, const char* why) {
    return InvalidArgument(std::string("scene.") + key + ": " + why);
  };
  if (!(max_depth_m > 0)) return fail("max_depth_m", "must be positive");
  if (!(voxel_size_m >= 0)) return fail("voxel_size_m", "must be >= 0");
  if (!(plane_distance_m > 0)) return fail("support.distance_m", "must be positive");
  if (plane_iterations < 1) return fail("support.iterations", "must be >= 1");
  if (max_plane_candidates < 1) return fail("support.max_candidates", "must be >= 1");
  if (!(min_plane_fraction > 0 && min_plane_fraction <= 1))
    return fail("support.min_fraction", "must be in (0, 1]");
  if (!up_hint.allFinite()) return fail("support.up_hint", "must be finite");
  if (!(min_height_m >= 0) || !(max_height_m > min_height_m))
    return fail("support.min_height_m", "must be >= 0 and below max_height_m");
  if (!(cluster_tolerance_m > 0)) return fail("clustering.tolerance_m", "must be positive");
  if (!(max_colour_distance >= 0)) return fail("clustering.max_colour_distance", "must be >= 0");
  if (!(junction_colour_distance >= 0))
    return fail("clustering.junction_colour_distance", "must be >= 0");
  if (!(junction_colour_convex_deg >= 0 && junction_colour_convex_deg < 180))
    return fail("clustering.junction_colour_convex_deg", "must be in [0, 180)");
  if (!(depth_edge_sigmas >= 0) || !(depth_edge_fraction >= 0 && depth_edge_fraction < 1))
    return fail("clustering.depth_edge", "needs sigmas >= 0 and a fraction in [0, 1)");
  if (split_concave) {
    if (!(normal_radius_m > 0)) return fail("clustering.normal_radius_m", "must be positive");
    if (!(smooth_angle_deg > 0)) return fail("clustering.smooth_angle_deg", "must be positive");
    if (!(concave_angle_deg >= 0)) return fail("clustering.concave_angle_deg", "must be >= 0");
    if (junction_strip_hops < 0) return fail("clustering.junction_strip_hops", "must be >= 0");
    if (min_segment_voxels < 0) return fail("clustering.min_segment_voxels", "must be >= 0");
  }
  if (merge_occluded) {
    if (!(occluder_margin_m >= 0)) return fail("occlusion.occluder_margin_m", "must be >= 0");
    if (!(occlusion_depth_step_m >= 0)) return fail("occlusion.depth_step_m", "must be >= 0");
    if (!(occlusion_depth_slope >= 0)) return fail("occlusion.depth_slope", "must be >= 0");
    if (occlusion_max_gap_pixels < 1) return fail("occlusion.max_gap_pixels", "must be >= 1");
    if (occlusion_min_votes < 1) return fail("occlusion.min_votes", "must be >= 1");
    if (!(occlusion_max_bend_deg >= 0 && occlusion_max_bend_deg < 180))
      return fail("occlusion.max_bend_deg", "must be in [0, 180)");
    if (!(occlusion_support_tolerance_m >= 0))
      return fail("occlusion.support_tolerance_m", "must be >= 0");
  }
  if (merge_contained &&
      (!(containment_fraction > 0 && containment_fraction <= 1) || !(containment_margin_m >= 0) ||
       !(containment_support_tolerance_m >= 0) || !std::isfinite(containment_max_bulge)))
    return fail("containment", "needs a fraction in (0, 1], a margin >= 0 and a tolerance >= 0");
  if (merge_rims && !(rim_min_coverage_deg > 0 && rim_min_coverage_deg <= 360))
    return fail("rim.min_coverage_deg", "must be in (0, 360]");
  if (min_object_points < 1 || max_object_points < min_object_points)
    return fail("min_object_points", "must be >= 1 and <= max_object_points");
  return Status::Ok();
}

}  // namespace affordance::core
