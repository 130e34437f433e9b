#pragma once
// Choosing the primitive type of a point set from the RANSAC fits of every type (Section 4.2.2):
// the most inliers wins subject to the study's sanity limits, optionally preferring simpler
// types and rejecting shapes implausible for the fitted points.
#include <optional>
#include <vector>

#include "core/primgeom/primgeom.h"
#include "core/primgeom/shape_model.h"

namespace affordance::core::primgeom {

struct Candidate {
  PrimitiveType type = PrimitiveType::kPlane;
  Coefficients coefficients;
  std::vector<int> inliers;  // indices into the cloud
};

// Index into `candidates` of the winner, nullopt when none is realistic.
// Realistic: plane inliers' hull area <= max_plane_area_m2, sphere/cylinder radius <=
// max_radius_m, cone volume <= max_cone_volume_m3 (plus the plausibility checks when enabled).
std::optional<std::size_t> SelectCandidate(const std::vector<Candidate>& candidates,
                                           const Points& cloud, const std::vector<int>& fitted,
                                           const PrimGeomConfig& config);

// Volume of the cone (apex, axis, half-angle) up to the plane through its farthest point.
float ConeVolume(const Coefficients& cone, const Points& cloud, const std::vector<int>& inliers);

}  // namespace affordance::core::primgeom
