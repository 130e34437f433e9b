#pragma once
// Joining the parts of an open container (internal to core/scene). Seen from above, the inside
// of a bowl, pot or mug is a surface of its own, cut from the outside at the rim; it lies within
// the container's footprint on the support and below its rim. A stacked object lies within the
// footprint too but above the top of what carries it, so height keeps it apart (support
// relations: what rests on something is higher than it).
//
// Segment B joins segment A (the one with more points) when at least `fraction` of B's points
// project onto the support inside A's 2-D convex hull grown by `margin`, and B's highest point is
// at most `margin` above A's highest point. Merges are transitive.
//
// With support_tolerance_m > 0, segments in a support contact (core/scene/support_contact.h)
// are never joined: a thin object lying on a larger one (a book on a book) passes the height
// test above, and an object lying across a smaller one (a can on a box) holds the smaller one in
// its footprint.
//
// With max_inner_bulge > 0, B is not joined when its surface bulges towards the sensor by more
// than that (core/scene/ray_bulge.h): a container's inside is concave and a box's top flat, but a
// ball resting in a bowl is convex, lies within the bowl's footprint and below its rim, and meets
// the bowl tangentially, with no support contact.
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/scene/scene.h"

namespace affordance::core::scene_internal {

struct ContainmentMergeOptions {
  float fraction = 0.9f;             // of B's points inside A's footprint
  float margin_m = 0.01f;            // (m) footprint growth and height allowance
  float support_tolerance_m = 0.0f;  // (m) SupportContacts tolerance; 0 = no veto
  float max_inner_bulge = 0.0f;      // RayBulge above which B stays apart; <= 0 = no veto
};

// Returns, per segment, the id of its merged group (the index of the group's largest segment).
std::vector<std::uint32_t> ContainmentGroups(
    const Points& points, const std::vector<std::vector<std::uint32_t>>& segments,
    const SupportPlane& support, const ContainmentMergeOptions& options);

}  // namespace affordance::core::scene_internal
