#include "core/scene/support_contact.h"

#include "core/util/quantile.h"

namespace affordance::core::scene_internal {

SupportContacts::SupportContacts(const Points& points,
                                 const std::vector<std::vector<std::uint32_t>>& segments,
                                 const SupportPlane& support, float tolerance_m)
    : tolerance_(tolerance_m) {
  if (tolerance_ <= 0) return;
  low_.resize(segments.size());
  high_.resize(segments.size());
  std::vector<float> heights;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    heights.clear();
    for (std::uint32_t i : segments[s]) heights.push_back(support.SignedHeight(points[i]));
    low_[s] = Quantile(heights, 0.05f);
    high_[s] = Quantile(heights, 0.95f);
  }
}

bool SupportContacts::RestsOn(std::uint32_t x, std::uint32_t y) const {
  if (tolerance_ <= 0 || x >= low_.size() || y >= low_.size()) return false;
  return low_[x] >= high_[y] - tolerance_ && high_[x] >= high_[y] + tolerance_;
}

}  // namespace affordance::core::scene_internal
