#pragma once
// Where a box crop cut its surroundings. A detector's box is centred on its object and holds it
// whole; what the box takes of the surroundings (the table, bits of neighbours) is cut by the
// box's faces. Once a background plane is removed, the faces of the crop's bounding box that the
// removed points reach are the faces where the box cut through the surroundings, and a piece of
// the rest that reaches none of them lies inside the box: a part of the object (an occluder in
// front of it may have cut it in pieces), not a neighbour's bit the box sliced off.
#include <cstdint>
#include <vector>

#include "core/cloud.h"

namespace affordance::core {

// The axis-aligned bounding box of a crop's points.
struct CropBounds {
  Point lo = Point::Zero(), hi = Point::Zero();
};
CropBounds BoundsOf(const Points& points);  // empty input: a zero box

// Bit f is set when a point of points[subset] lies within `margin` of face f of `box`
// (f = 2 axis + (0 low side, 1 high side); x, y, z).
std::uint8_t FacesReached(const Points& points, const std::vector<std::uint32_t>& subset,
                          const CropBounds& box, float margin);

// The union of the Euclidean clusters (cluster_tolerance) of points[subset] that reach none of
// the `cut` faces within `margin` and hold at least min_fraction of the subset, as indices into
// `points` in the subset's order; empty when there is none or `cut` is 0.
std::vector<std::uint32_t> InteriorPieces(const Points& points,
                                          const std::vector<std::uint32_t>& subset,
                                          const CropBounds& box, std::uint8_t cut, float margin,
                                          float cluster_tolerance, float min_fraction);

}  // namespace affordance::core
