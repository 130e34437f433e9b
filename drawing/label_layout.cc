#include "drawing/label_layout.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace affordance::drawing {

bool Box::Overlaps(const Box& o, double gap) const {
  return x < o.x + o.width + gap && o.x < x + width + gap && y < o.y + o.height + gap &&
         o.y < y + height + gap;
}

namespace {

Box Clamp(Box b, const Box& bounds) {
  b.x = std::clamp(b.x, bounds.x, std::max(bounds.x, bounds.x + bounds.width - b.width));
  b.y = std::clamp(b.y, bounds.y, std::max(bounds.y, bounds.y + bounds.height - b.height));
  return b;
}

double OverlapArea(const Box& a, const Box& b) {
  const double w = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double h = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0;
}

}  // namespace

std::vector<Box> PlaceLabels(const std::vector<LabelRequest>& requests, const Box& bounds,
                             double gap) {
  std::vector<std::size_t> order(requests.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return requests[a].anchor_x < requests[b].anchor_x;
  });
  std::vector<Box> placed(requests.size());
  std::vector<Box> taken;
  for (std::size_t index : order) {
    const LabelRequest& r = requests[index];
    const double step = r.height + gap;
    // Candidates in order of preference: above (rising), below (falling), then sideways.
    std::vector<Box> candidates;
    const Box above{r.anchor_x - r.width / 2, r.anchor_y - r.height - 2 * gap, r.width, r.height};
    for (double dx : {0.0, -0.5, 0.5, -1.0, 1.0, -1.5, 1.5}) {
      for (int k = 0; k < 24; ++k) {
        candidates.push_back(
            {above.x + dx * (r.width + gap), above.y - k * step, r.width, r.height});
        candidates.push_back(
            {above.x + dx * (r.width + gap), r.anchor_y + 2 * gap + k * step, r.width, r.height});
      }
    }
    Box best = Clamp(candidates.front(), bounds);
    double best_overlap = INFINITY;
    for (const Box& candidate : candidates) {
      const Box b = Clamp(candidate, bounds);
      double overlap = 0;
      for (const Box& t : taken) {
        overlap += b.Overlaps(t, gap) ? OverlapArea(b, t) + 1 : 0;
      }
      if (overlap < best_overlap) {
        best_overlap = overlap;
        best = b;
        if (overlap == 0) break;
      }
    }
    placed[index] = best;
    taken.push_back(best);
  }
  return placed;
}

double NiceScaleLength(double max_m) {
  if (!(max_m > 0)) return 0;
  const double decade = std::pow(10.0, std::floor(std::log10(max_m)));
  for (double factor : {5.0, 2.0, 1.0}) {
    if (factor * decade <= max_m * (1 + 1e-9)) return factor * decade;
  }
  return decade;
}

}  // namespace affordance::drawing
