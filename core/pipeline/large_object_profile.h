#pragma once
// The large-object profile: one configuration serves table-top objects and furniture. The query
// itself says which it is: a cloud whose largest robust extent reaches min_extent_m (a drawer, a
// door, a bed or its box crop: furniture pieces are 0.45-2.2 m, their crops larger still) is
// described with the settings below, chosen on the synthetic furniture learn rooms
// (docs/eval/furniture.md); a smaller one (the study's table-top objects are under 0.3 m, their
// detector crops under 0.4 m) keeps the configuration as given. Taught and asked clouds pass the
// same gate, so a piece of furniture is compared with furniture described alike.
#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

struct LargeObjectProfile {
  bool enabled = true;
  float min_extent_m = 0.40f;  // largest robust extent (LargestRobustExtent) at or above this
  // What a large cloud is described with instead of the configured values.
  float voxel_leaf_m = 0.02f;     // one point per voxel for a Kinect's and a ToF camera's spacing
  int max_background_planes = 2;  // the floor and the wall behind the piece
  // Kept: with pieces taught by their crops, taught and asked extents are both a box's
  // (docs/eval/furniture.md: off costs 6.5 points on the learn rooms).
  bool absolute_size = true;
  bool surface_split = true;  // organized crops: the surfaces that leave the box are dropped
  // isolation.surfaces.box_margin_m of a large cloud (the crop box prior, surface_split.h): the
  // detector's box grown by this makes the crop; 0: off.
  float crop_box_margin_m = 0.f;

  // InvalidArgument "large_objects.<key>: <why>" for the first key out of range.
  Status Validate() const;
};

// The largest spread of the finite points along their principal axes, between the 5th and 95th
// percentiles as the shape descriptor measures extents (flying pixels and stray neighbours do not
// widen it), in metres; 0 for fewer than 3 points. Points are subsampled evenly to at most 4096.
float LargestRobustExtent(const Points& points);

// True when the profile is enabled and the cloud's largest robust extent reaches min_extent_m.
bool TakesLargeObjectProfile(const Cloud& cloud, const LargeObjectProfile& profile);

}  // namespace affordance::core
