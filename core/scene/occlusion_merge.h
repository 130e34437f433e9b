#pragma once
// Re-joining the parts of an object that an occluder in front of it cuts in two, using the
// organized image (internal to core/scene).
//
// Scan every row and every column of the image. Where a run of pixels of segment A ends, walk on
// past pixels that are invalid or nearer than A's last pixel by at least `occluder_margin_m` (the
// occluder; at least one such nearer pixel is required, so directly adjacent segments and sensor
// shadows never vote) until the first pixel that is not nearer. If it belongs to another
// segment B, whose depth there is consistent with A's across the gap
//   |z_B - z_A| <= depth_step + depth_slope * |lateral 3-D gap|,
// the line votes for (A, B). Pairs with at least min_votes lines are merged (transitively).
// With max_bend_deg > 0 a line votes only if the surface runs on across the gap: the directions
// of A's last and B's first bend_pixels pixels along the line (3-D tangents) each lie within
// max_bend_deg of the chord from A's end to B's start (a box face continues straight behind the
// occluder; two different faces either side of it meet at an angle).
// `kept_apart`, if given, names pairs never merged whatever their votes (segments in a support
// contact, core/scene/support_contact.h: the book a mug stands on, seen on both sides of it).
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/search/euclidean_clusters.h"

namespace affordance::core::scene_internal {

struct OcclusionMergeOptions {
  float occluder_margin_m = 0.02f;  // (m) a gap pixel must be this much nearer (along z)
  float depth_step_m = 0.02f;       // (m) allowed depth difference across the gap ...
  float depth_slope = 0.5f;         // ... plus this times the lateral gap (surfaces seen obliquely)
  int max_gap_pixels = 120;         // longest occluded stretch bridged along a line
  float max_invalid_fraction = 0.6f;  // of the gap pixels that may be invalid
  int min_votes = 6;                  // scan lines supporting a pair
  float max_bend_deg = 0.0f;
  int bend_pixels = 4;
};

// cloud: organized; segments: disjoint lists of indices into it. Returns, per segment, the id of
// its merged group (the smallest segment index of the group). Without organisation every
// segment is its own group.
std::vector<std::uint32_t> OcclusionGroups(const Cloud& cloud,
                                           const std::vector<std::vector<std::uint32_t>>& segments,
                                           const OcclusionMergeOptions& options,
                                           const LinkPredicate& kept_apart = {});

}  // namespace affordance::core::scene_internal
