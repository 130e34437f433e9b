#pragma once
// Joining the inside of a round open container to its outside across the rim (internal to
// core/scene). Seen obliquely, a bowl, pot or mug shows the outside of its near wall and the
// inside of its far wall; the near rim hides the inside's near half, so the two parts are two
// half-moons on the support and neither lies within the other's footprint (the containment merge,
// core/scene/containment_merge.h, needs one inside the other). What marks them as one container
// is the rim: the top of the outside is the near arc of one circle, the top of the inside its far
// arc, and the whole container stands under that circle.
//
// Segments A and B join when their tops (98th percentiles of height over the support) differ by
// at most `top_tolerance_m`, and their top bands (points within `band_m` of their own top),
// projected on the support, fit one circle (algebraic least squares) whose radius is in
// [min_radius_m, max_radius_m], whose RMS residual is at most `max_residual` times the radius,
// which the two bands go round over at least `min_coverage_deg` (two neighbouring mugs give two
// arcs of two circles, one box top a filled square, neither a ring), and under which (within
// `margin_m` of the radius) lie at least `fraction` of both segments' points. Merges are
// transitive.
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/scene/scene.h"

namespace affordance::core::scene_internal {

struct RimMergeOptions {
  float top_tolerance_m = 0.015f;
  float band_m = 0.01f;
  float min_radius_m = 0.02f, max_radius_m = 0.15f;
  float max_residual = 0.12f;
  float min_coverage_deg = 210.0f;
  float margin_m = 0.015f;
  float fraction = 0.85f;
};

// Returns, per segment, the id of its merged group (the index of one of its segments).
std::vector<std::uint32_t> RimGroups(const Points& points,
                                     const std::vector<std::vector<std::uint32_t>>& segments,
                                     const SupportPlane& support, const RimMergeOptions& options);

}  // namespace affordance::core::scene_internal
