#include "core/scene/depth_edges.h"

#include <algorithm>
#include <cmath>

namespace affordance::core::scene_internal {
namespace {

std::uint64_t PairKey(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
}

}  // namespace

DepthEdges::DepthEdges(const Cloud& cloud, const std::vector<std::uint32_t>& pixel_voxel,
                       const Points& voxel_centroids, const DepthEdgeOptions& options)
    : centroids_(voxel_centroids),
      options_(options),
      scale_(options.sigmas * options.axial_sigma_at_1m_m),
      on_edge_(voxel_centroids.size(), false) {
  const std::size_t w = cloud.width, h = cloud.height;
  if (!cloud.organized() || pixel_voxel.size() != w * h) return;
  // One entry per observed pixel pair, the jump flag in the lowest bit; sorted, then counted.
  std::vector<std::uint64_t> observed;
  const auto visit = [&](std::size_t p, std::size_t q) {
    const std::uint32_t a = pixel_voxel[p], b = pixel_voxel[q];
    if (a == kNoVoxel || b == kNoVoxel || a == b) return;
    const float zp = cloud.points[p].z(), zq = cloud.points[q].z();
    const float near = std::min(zp, zq);
    const bool jump = std::abs(zp - zq) > Threshold(near);
    if (jump) on_edge_[a] = on_edge_[b] = true;
    observed.push_back((PairKey(a, b) << 1) | (jump ? 1u : 0u));
  };
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x) {
      const std::size_t p = y * w + x;
      if (x + 1 < w) visit(p, p + 1);
      if (y + 1 < h) visit(p, p + w);
    }
  }
  std::sort(observed.begin(), observed.end());
  for (std::uint64_t o : observed) {
    const std::uint64_t key = o >> 1;
    if (keys_.empty() || keys_.back() != key) {
      keys_.push_back(key);
      counts_.emplace_back();
    }
    ++((o & 1) != 0 ? counts_.back().jumps : counts_.back().smooth);
  }
}

PixelPairCount DepthEdges::Between(std::uint32_t a, std::uint32_t b) const {
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), PairKey(a, b));
  if (it == keys_.end() || *it != PairKey(a, b)) return {};
  return counts_[static_cast<std::size_t>(it - keys_.begin())];
}

bool DepthEdges::Separated(std::uint32_t a, std::uint32_t b) const {
  const PixelPairCount c = Between(a, b);
  if (c.jumps + c.smooth > 0)
    return static_cast<float>(c.jumps) >
           options_.jump_fraction * static_cast<float>(c.jumps + c.smooth);
  const float za = centroids_[a].z(), zb = centroids_[b].z();
  return on_edge_[a] && on_edge_[b] && std::abs(za - zb) > Threshold(std::min(za, zb));
}

}  // namespace affordance::core::scene_internal
