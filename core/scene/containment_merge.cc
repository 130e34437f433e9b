#include "core/scene/containment_merge.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <vector>

#include "core/scene/ray_bulge.h"
#include "core/scene/scene_threads.h"
#include "core/scene/support_contact.h"
#include "core/scene/support_hull.h"

namespace affordance::core::scene_internal {
std::vector<std::uint32_t> ContainmentGroups(
    const Points& points, const std::vector<std::vector<std::uint32_t>>& segments,
    const SupportPlane& support, const ContainmentMergeOptions& o) {
  const std::size_t n = segments.size();
  std::vector<std::uint32_t> group(n);
  std::iota(group.begin(), group.end(), 0u);
  std::vector<float> top(n, -INFINITY);
  for (std::size_t s = 0; s < n; ++s) {
    for (std::uint32_t i : segments[s]) top[s] = std::max(top[s], support.SignedHeight(points[i]));
  }
  const SupportContacts contacts(points, segments, support, o.support_tolerance_m);
  std::vector<std::uint32_t> order(n);  // largest first
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return segments[a].size() > segments[b].size();
  });
  // Every footprint that may be needed, on both cores (a hull depends on its segment alone).
  std::vector<std::optional<SupportHull>> footprints(n);
  ParallelFor(n, kSceneThreads, [&](std::size_t s) {
    if (segments[s].size() >= 3) footprints[s].emplace(points, segments[s], support.normal);
  });
  // Convex segments (a ball) are never anyone's inside; judged once, when first a candidate.
  std::vector<signed char> convex(n, -1);
  const auto is_convex = [&](std::uint32_t b) {
    if (convex[b] < 0) {
      const std::optional<float> bulge = RayBulge(points, segments[b]);
      convex[b] = bulge && *bulge > o.max_inner_bulge ? 1 : 0;
    }
    return convex[b] == 1;
  };
  for (std::size_t ia = 0; ia < n; ++ia) {
    const std::uint32_t a = order[ia];
    if (group[a] != a || segments[a].size() < 3) continue;  // already inside another
    const SupportHull& footprint = *footprints[a];
    if (footprint.empty()) continue;
    for (std::size_t ib = ia + 1; ib < n; ++ib) {
      const std::uint32_t b = order[ib];
      if (group[b] != b || segments[b].empty() || top[b] > top[a] + o.margin_m ||
          contacts.InContact(a, b))
        continue;
      const std::size_t stride = std::max<std::size_t>(segments[b].size() / 200, 1);
      std::size_t tested = 0, inside = 0;
      for (std::size_t k = 0; k < segments[b].size(); k += stride, ++tested) {
        inside += footprint.Contains(points[segments[b][k]], o.margin_m) ? 1 : 0;
      }
      if (static_cast<float>(inside) < o.fraction * static_cast<float>(tested)) continue;
      if (o.max_inner_bulge > 0 && is_convex(b)) continue;
      group[b] = a;
    }
  }
  for (std::size_t s = 0; s < n; ++s) {  // B may itself hold segments merged into it
    while (group[group[s]] != group[s]) group[s] = group[group[s]];
  }
  return group;
}

}  // namespace affordance::core::scene_internal
