#pragma once
// How far a segment's surface bulges towards the sensor (internal to core/scene): the sign of its
// convexity as the camera sees it, from its points alone (organized or not). The sensor sits at
// the origin of the sensor frame. With c the segment's centroid and r = c / |c| the ray through
// it, the bulge is the depth along r of the centroid minus the mean depth of the segment's points
// that lie nearest that ray (within core_fraction of the segment's lateral RMS spread s about it),
// divided by s:
//   convex bodies (a ball, a box's corner) bulge > 0: their surface stands in front of their
//     centroid (a hemisphere seen face on: 0.5 R / 0.82 R = 0.61, 0.59 over its central core);
//   flat faces (a box's top) give about 0;
//   the inside of an open container (a bowl's dish, a mug's far inner wall and floor) gives < 0:
//     the surface lies behind its centroid.
// The containment merge uses it to keep a ball resting in a bowl out of the bowl
// (core/scene/containment_merge.h): a container's inside is concave, what lies in it is not.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/cloud.h"

namespace affordance::core::scene_internal {

struct RayBulgeOptions {
  float core_fraction = 0.3f;  // the points within this share of s of the ray are the core
  int min_core_points = 20;    // fewer core points: no answer (a ring, a sliver)
  int max_points = 3000;       // at most this many points are read (evenly strided)
};

// nullopt when the segment is empty, its centroid sits at the sensor, or its core is too small.
std::optional<float> RayBulge(const Points& points, const std::vector<std::uint32_t>& segment,
                              const RayBulgeOptions& options = {});

}  // namespace affordance::core::scene_internal
