#pragma once
// What rests on what among the segments of a scene (internal to core/scene): support relations
// between segments standing on the support plane. A segment X rests on Y when it starts at Y's
// top and rises above it by more than a tolerance t (a body of its own, not a face of Y). With
// low and high the 5th and 95th percentiles of a segment's heights over the support,
//   X rests on Y  <=>  low(X) >= high(Y) - t  and  high(X) >= high(Y) + t.
// A book lying on a book, a can lying across a box and a mug standing on a book rest on what
// carries them; a container's inside reaches below its rim, and a box's top face, cut from its
// sides, does not rise above them, so neither rests on its own object. The merges refuse to join
// segments in contact (core/scene/containment_merge.h, core/scene/occlusion_merge.h).
#include <cstdint>
#include <vector>

#include "core/cloud.h"
#include "core/scene/scene.h"

namespace affordance::core::scene_internal {

class SupportContacts {
 public:
  // tolerance_m <= 0: no contact is ever reported (the percentiles are not computed).
  SupportContacts(const Points& points, const std::vector<std::vector<std::uint32_t>>& segments,
                  const SupportPlane& support, float tolerance_m);
  bool RestsOn(std::uint32_t x, std::uint32_t y) const;
  // Either rests on the other.
  bool InContact(std::uint32_t a, std::uint32_t b) const { return RestsOn(a, b) || RestsOn(b, a); }

 private:
  float tolerance_ = 0;
  std::vector<float> low_, high_;
};

}  // namespace affordance::core::scene_internal
