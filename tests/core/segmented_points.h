// Test helper: a cloud built point by point with the segment each point belongs to, the input
// of the scene merges (containment, rim) in their unit tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/cloud.h"

namespace affordance::core::scene_internal {

struct SegmentedPoints {
  Points points;
  std::vector<std::vector<std::uint32_t>> segments;

  // Appends `p` to the cloud and its index to `segment` (created, with any before it, if new).
  void Add(const Point& p, std::size_t segment) {
    if (segments.size() <= segment) segments.resize(segment + 1);
    points.push_back(p);
    segments[segment].push_back(static_cast<std::uint32_t>(points.size() - 1));
  }
};

}  // namespace affordance::core::scene_internal
