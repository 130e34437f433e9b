#pragma once
// Splitting a cloud of object voxels at concave edges (in the spirit of LCCP, Stein et al. 2014:
// objects are convex-ish, and where two objects touch -- a box stacked on another, a mug against
// a box -- the visible surfaces meet in a concave crease). Internal to core/scene.
//
// Method: (1) PCA normals over a radius, oriented to the viewpoint; (2) smooth surface patches by
// region growing (a neighbour joins when its normal is within smooth_angle of the current
// seed's; only low-curvature members keep growing, as pcl::RegionGrowing); (3) for every pair
// of adjacent patches the convexity of their junction, measured on strips of each patch along
// the shared boundary (centroids c1, c2 and mean normals n1, n2 of the strips):
//   convex  <=>  (n1 - n2) . (c1 - c2) >= 0                    (LCCP's criterion, eq. 3 there)
// and a junction is cut when it is concave and the normals differ by more than concave_angle.
// (4) connected components over the kept junctions; components smaller than min_segment_voxels
// are absorbed into the neighbouring component they share most adjacency with.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/search/euclidean_clusters.h"

namespace affordance::core::scene_internal {

struct ConvexSegmentOptions {
  float neighbour_radius_m = 0.012f;  // (m) adjacency between voxel centroids
  float normal_radius_m = 0.015f;     // (m) PCA neighbourhood of a normal
  float smooth_angle_deg = 8.0f;      // region growing: max normal change seed -> neighbour
  float curvature_threshold = 0.04f;  // lambda_min / sum(lambda): above it a voxel stops growth
  float concave_angle_deg = 10.0f;    // concave junctions whose normals differ more are cut
  int strip_hops = 3;                 // boundary strip depth (adjacency hops) for the test
  int min_segment_voxels = 30;        // smaller components are absorbed by a neighbour
  // With colours: a junction whose strips' mean colours differ by more than this (0..255 RGB
  // distance) is cut whatever its shape (two stacked books of different covers); 0 = off.
  float junction_colour_distance = 0.0f;
  // If > 0: a colour edge where the junction is convex and its normals differ by more than this
  // is a crease: one body's differently printed faces (a box's printed side and its plain top, a
  // mug's rim). A crease joins its two sides unless their components also meet at a colour edge
  // within one smooth surface or at a concave edge: where touching or stacked bodies meet, some
  // junction between them is flat or concave (a low box against a taller one).
  float colour_cut_convex_deg = 0.0f;
  // With colours and a colour distance: a small component is absorbed only by a neighbour whose
  // colour along their junction is within junction_colour_distance of its own mean.
  bool absorb_by_colour = false;
};

// Returns groups of indices into `points` (every point in exactly one group), ordered by their
// smallest index. `viewpoint` orients the normals (the sensor origin for a Kinect frame).
// `colours` (mean RGB per point, 0..255) may be empty; then no colour test is made. `linkable`,
// if given, removes the neighbour pairs it rejects from the adjacency (a depth edge between them,
// core/scene/depth_edges.h): patches do not grow, and segments do not join, across them.
std::vector<std::vector<std::uint32_t>> ConvexSegments(
    const Points& points, const Eigen::Vector3f& viewpoint, const ConvexSegmentOptions& options,
    const std::vector<Eigen::Vector3f>& colours = {}, const LinkPredicate& linkable = {});

}  // namespace affordance::core::scene_internal
