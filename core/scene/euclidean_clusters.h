#pragma once
// Euclidean clustering: connected components of the graph linking points closer than tolerance
// (internal to core/scene).
#include <cstdint>
#include <functional>
#include <vector>

#include "core/cloud.h"

namespace affordance::core::scene_internal {

// Each cluster lists indices into `points`; clusters in order of their smallest index.
// `linkable(a, b)`, if given, must also hold for two neighbours to be linked (e.g. similar colour).
std::vector<std::vector<std::uint32_t>> EuclideanClusters(
    const Points& points, float tolerance,
    const std::function<bool(std::uint32_t, std::uint32_t)>& linkable = {});

}  // namespace affordance::core::scene_internal
