#pragma once
// Placement of text labels next to the things they name, without overlap, and the length of a
// scale bar: the geometry of the pictures, free of cairo so it can be tested on its own.
#include <vector>

namespace affordance::drawing {

struct Box {
  double x = 0, y = 0, width = 0, height = 0;  // top-left corner and size, y downwards
  bool Overlaps(const Box& other, double gap = 0) const;
};

struct LabelRequest {
  double anchor_x = 0, anchor_y = 0;  // the point named (top of the object), pixels
  double width = 0, height = 0;       // the label's size
};

// One box per request, inside `bounds` where it fits, none overlapping another (with `gap`
// between them) as long as the bounds have room: each label is tried centred above its anchor,
// then further up, then below, then shifted sideways; requests are placed left to right.
std::vector<Box> PlaceLabels(const std::vector<LabelRequest>& requests, const Box& bounds,
                             double gap = 2);

// The longest 1, 2 or 5 x 10^k metres not above `max_m` (0 when max_m <= 0).
double NiceScaleLength(double max_m);

}  // namespace affordance::drawing
