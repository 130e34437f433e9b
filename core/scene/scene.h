#pragma once
// Raw-scene object extraction: from one Kinect frame (organized or not) to the object candidates
// standing on the dominant supporting plane (the table), as in the study's preprocessing of a
// scene into object point clouds. Pure function of its input, thread-safe.
//
// Method: drop non-finite points and points deeper than max_depth_m (background); voxelise (keeping
// the map back to input indices); RANSAC the dominant plane (the support); keep voxels in a
// height band above it and over its 2-D convex hull; cluster the kept voxels (Euclidean, or split
// at concave junctions, split_concave); on an organized cloud re-join the parts of an object that
// an occluder cuts in two (merge_occluded) and the inside of an open container to its outside
// (merge_contained); map every voxel back to all input points inside it;
// keep objects within the size limits.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

struct SceneConfig {
  float max_depth_m = 2.0f;     // points with z (along the optical axis) beyond this are background
  float voxel_size_m = 0.005f;  // leaf (m) for plane search and clustering; 0 = no voxelisation
  // Support plane (RANSAC on voxel centroids).
  float plane_distance_m = 0.012f;  // inlier distance (m)
  int plane_iterations = 300;
  float min_plane_fraction = 0.10f;  // of the valid voxels; below it there is no support plane
  // If non-zero: the support's normal must lie within max_support_tilt_deg of this direction
  // (sensor frame, e.g. (0,-1,0) = image up); planes failing it (walls) are skipped.
  Eigen::Vector3f up_hint = Eigen::Vector3f::Zero();
  float max_support_tilt_deg = 60.0f;
  int max_plane_candidates = 3;
  // Height band above the support (m); points below min_height_m belong to the table.
  float min_height_m = 0.015f;
  float max_height_m = 0.50f;
  bool restrict_to_support_hull = true;  // keep only what stands over the support's convex hull
  float hull_margin_m = 0.02f;           // (m) the hull is grown by this
  // Euclidean clustering of the kept voxels.
  float cluster_tolerance_m = 0.012f;  // (m) neighbour distance between voxel centroids
  // If > 0 and the cloud has colour: neighbours are linked only when their mean voxel colours
  // differ by at most this (Euclidean distance in 0..255 RGB) -- separates touching objects.
  float max_colour_distance = 0.0f;
  // Splitting clusters at concave junctions (touching and stacked objects; see
  // core/scene/convex_segments.h). Off: plain Euclidean clusters.
  bool split_concave = true;
  float normal_radius_m = 0.015f;     // (m) PCA neighbourhood of a voxel normal
  float smooth_angle_deg = 8.0f;      // patch growing: max normal change between neighbours
  float curvature_threshold = 0.04f;  // voxels curvier than this do not grow a patch further
  float concave_angle_deg = 10.0f;    // concave junctions whose normals differ more are cut
  int junction_strip_hops = 2;        // depth of the strips along a junction (adjacency hops)
  int min_segment_voxels = 30;        // smaller pieces are absorbed by their best neighbour
  // If > 0 and the cloud has colour: patch junctions whose mean colours differ by more than this
  // (0..255 RGB distance) are cut. The colour cut, its 15 on chromaticity and the containment
  // merge below were chosen on the mOSD learn frames (cross-validated by frame,
  // tools/scene_validation); docs/EVALUATION.md "Raw scenes: validation".
  float junction_colour_distance = 15.0f;
  // Compare chromaticity (255 * rgb / (r + g + b)) instead of RGB: faces of one box lit
  // differently keep the same chromaticity.
  bool junction_chromaticity = true;
  // If > 0: colour edges are not cut at convex creases sharper than this (degrees between the
  // faces' normals; core/scene/convex_segments.h): one body's differently printed faces. 45 was
  // chosen on the learn frames plus the SYNTHETIC scenes (cross-validated by frame; 4 of 5 folds;
  // docs/EVALUATION.md "Raw scenes: parameters chosen on the learn frames").
  float junction_colour_convex_deg = 45.0f;
  // Small pieces (min_segment_voxels) join only a neighbour of their colour (the colour cut's
  // distance and space). This, depth_edge_sigmas and occlusion_max_bend_deg were chosen on the
  // learn frames plus SYNTHETIC crowded scenes (tools/scene_validation --synthetic 60;
  // docs/EVALUATION.md "Raw scenes").
  bool absorb_by_colour = true;
  // On an organized cloud: voxels on two sides of a depth edge of the image (a jump between
  // neighbouring pixels above depth_edge_sigmas times the Kinect's axial noise at that depth, in
  // more than depth_edge_fraction of their pixel pairs; core/scene/depth_edges.h) are not
  // neighbours for the concave split. 0 sigmas = off.
  float depth_edge_sigmas = 4.0f;
  float depth_edge_fraction = 0.5f;
  // Re-joining parts of an object cut by an occluder in front of it, on the organized image
  // (see core/scene/occlusion_merge.h). Ignored for unorganized clouds.
  bool merge_occluded = true;
  float occluder_margin_m = 0.02f;       // (m) occluder pixels are at least this much nearer
  float occlusion_depth_step_m = 0.02f;  // (m) depth difference allowed across the occluded gap
  float occlusion_depth_slope = 0.5f;    // ... plus this times the lateral 3-D gap
  int occlusion_max_gap_pixels = 120;
  int occlusion_min_votes = 12;  // image rows/columns that must support a merge (learn frames)
  // A line votes only where the surface runs on straight across the gap, within this angle
  // (core/scene/occlusion_merge.h); 0 = off.
  float occlusion_max_bend_deg = 25.0f;
  // Segments in a support contact (core/scene/support_contact.h, this height tolerance in m) are
  // not joined across an occluder; 0 = off.
  float occlusion_support_tolerance_m = 0.0f;
  // Joining the inside of an open container to its outside (core/scene/containment_merge.h):
  // a segment mostly within a larger one's footprint on the support and not above its top.
  bool merge_contained = true;
  float containment_fraction = 0.7f;
  // (m) 0.02 chosen on learn + synthetic + the SYNTHETIC container scenes, with the support
  // contacts and the rim merge (every fold; docs/EVALUATION.md "Raw scenes: parameters chosen").
  float containment_margin_m = 0.02f;
  // Segments in a support contact (core/scene/support_contact.h, this height tolerance in m) are
  // not joined by containment: a book on a book, a can lying across a box; 0 = off. Chosen on the
  // learn frames plus SYNTHETIC crowded scenes with books and lying cans (docs/EVALUATION.md
  // "Raw scenes"); occlusion_support_tolerance_m changed nothing there and stays off.
  float containment_support_tolerance_m = 0.01f;
  // A segment whose surface bulges towards the sensor by more than this (core/scene/ray_bulge.h:
  // depth of its centroid behind its central surface over its lateral spread; a ball about 0.6,
  // a flat face 0, a container's inside < 0) is not joined by containment: a ball in a bowl.
  // <= 0 = off. 0.2 chosen on learn + synthetic + the SYNTHETIC container scenes (4 of 5 folds;
  // 0.05 to 0.2 tie on recall; docs/EVALUATION.md "Raw scenes: parameters chosen").
  float containment_max_bulge = 0.2f;
  // An unorganized single-view Kinect frame is first put back on its 640x480 pixel grid
  // (core/scene/image_reprojection.h), so the depth edges and the occlusion merge run on it; a
  // cloud that does not re-project (other intrinsics, resampled, several views) is segmented
  // unorganized.
  bool reproject_unorganized = true;
  // Joining the inside of a round open container to its outside across their common rim, when
  // the two are half-moons on the support that neither the containment merge nor convexity joins
  // (core/scene/rim_merge.h): their top bands go round one circle over at least
  // rim_min_coverage_deg and both stand under it. 210 was chosen on the learn frames plus the
  // SYNTHETIC scenes with and without containers (cross-validated by frame, 4 of 5 folds;
  // docs/EVALUATION.md "Raw scenes: parameters chosen on the learn frames").
  bool merge_rims = true;
  float rim_min_coverage_deg = 210.0f;
  int min_object_points = 300;  // full-resolution input points per object
  int max_object_points = 200000;
  std::uint32_t seed = 42;  // RANSAC: the result is deterministic for a given seed
  // InvalidArgument naming the field by its configuration key ("scene.support.distance_m: ...").
  Status Validate() const;
};

struct OrientedBox {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();  // columns: principal axes, major first
  Eigen::Vector3f extents = Eigen::Vector3f::Zero();   // full side lengths along those axes (m)
};

struct SceneObject {
  std::vector<std::uint32_t> indices;  // into the input cloud, ascending
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  OrientedBox box;
  std::size_t point_count() const { return indices.size(); }
};

struct SupportPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, pointing to the sensor's side
  float offset = 0;                                   // normal . p + offset = signed height
  std::size_t inlier_points = 0;                      // input points within plane_distance_m
  float SignedHeight(const Eigen::Vector3f& p) const { return normal.dot(p) + offset; }
};

// Where SegmentScene spent its time, stage by stage (consecutive, non-overlapping), in ms.
struct SegmentationProfile {
  double voxel_grid_ms = 0;  // valid points, voxel grid
  double support_ms = 0;     // support plane RANSAC, the points above it within its hull
  double clusters_ms = 0;    // colours, clustering (convex segments or Euclidean components)
  double merge_ms = 0;       // occlusion and containment merges
  double objects_ms = 0;     // size limits, boxes, ordering
};

struct SceneSegmentation {
  std::vector<SceneObject> objects;  // largest first
  bool has_support = false;          // false: no plane found, everything valid was clustered
  SupportPlane support;
  SegmentationProfile profile;
};

// InvalidArgument for a bad config, an organized cloud whose size is not width*height, or a cloud
// without any valid point; ResourceExhausted when the valid extent is too large for voxel_size_m.
StatusOr<SceneSegmentation> SegmentScene(const Cloud& cloud, const SceneConfig& config = {});
StatusOr<std::vector<SceneObject>> ExtractObjects(const Cloud& cloud,
                                                  const SceneConfig& config = {});

// Centroid and PCA box of the given points (exposed for tests and reuse).
OrientedBox FitOrientedBox(const Points& points, const std::vector<std::uint32_t>& indices,
                           Eigen::Vector3f* centroid);

}  // namespace affordance::core
