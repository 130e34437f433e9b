#include "core/scene/depth_edges.h"

#include <algorithm>
#include <cmath>

namespace affordance::core::scene_internal {
DepthEdges::DepthEdges(const Cloud& cloud, const std::vector<std::uint32_t>& pixel_voxel,
                       std::size_t voxels, const DepthEdgeOptions& options)
    : options_(options),
      scale_(options.sigmas * options.axial_sigma_at_1m_m),
      on_edge_(voxels, false),
      offsets_(voxels + 1, 0) {
  const std::size_t w = cloud.width, h = cloud.height;
  if (!cloud.organized() || pixel_voxel.size() != w * h) return;
  // Two passes over the pixel pairs between different voxels: count them per lower voxel, then
  // file (higher voxel, jump flag) under it; each voxel's short list is then sorted and counted.
  const auto each_pair = [&](const auto& use) {
    for (std::size_t y = 0; y < h; ++y) {
      for (std::size_t x = 0; x < w; ++x) {
        const std::size_t p = y * w + x;
        const std::uint32_t a = pixel_voxel[p];
        if (a == kNoVoxel) continue;
        for (const std::size_t q : {x + 1 < w ? p + 1 : p, y + 1 < h ? p + w : p}) {
          const std::uint32_t b = pixel_voxel[q];
          if (b != kNoVoxel && b != a) use(p, q, std::min(a, b), std::max(a, b));
        }
      }
    }
  };
  each_pair([&](std::size_t, std::size_t, std::uint32_t lo, std::uint32_t) { ++offsets_[lo + 1]; });
  for (std::size_t v = 0; v < voxels; ++v) offsets_[v + 1] += offsets_[v];
  std::vector<std::uint64_t> filed(offsets_[voxels]);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  each_pair([&](std::size_t p, std::size_t q, std::uint32_t lo, std::uint32_t hi) {
    const float zp = cloud.points[p].z(), zq = cloud.points[q].z();
    const bool jump = std::abs(zp - zq) > Threshold(std::min(zp, zq));
    if (jump) on_edge_[lo] = on_edge_[hi] = true;
    filed[fill[lo]++] = (std::uint64_t{hi} << 1) | (jump ? 1u : 0u);
  });
  // Compress every voxel's list to one entry per neighbouring voxel.
  std::uint32_t out = 0;
  for (std::size_t v = 0; v < voxels; ++v) {
    const auto begin = filed.begin() + offsets_[v], end = filed.begin() + offsets_[v + 1];
    std::sort(begin, end);
    offsets_[v] = out;
    for (auto it = begin; it != end; ++it) {
      const auto other = static_cast<std::uint32_t>(*it >> 1);
      if (out == offsets_[v] || others_.back() != other) {
        others_.push_back(other);
        counts_.emplace_back();
        ++out;
      }
      ++((*it & 1) != 0 ? counts_.back().jumps : counts_.back().smooth);
    }
  }
  offsets_[voxels] = out;
}

PixelPairCount DepthEdges::Between(std::uint32_t a, std::uint32_t b) const {
  const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
  if (hi >= on_edge_.size()) return {};
  for (std::uint32_t k = offsets_[lo]; k < offsets_[lo + 1]; ++k) {
    if (others_[k] == hi) return counts_[k];
  }
  return {};
}

bool DepthEdges::Separated(std::uint32_t a, std::uint32_t b) const {
  if (!on_edge_[a] && !on_edge_[b]) return false;  // no jump touches either
  const PixelPairCount c = Between(a, b);
  if (c.jumps + c.smooth > 0) {
    return static_cast<float>(c.jumps) >
           options_.jump_fraction * static_cast<float>(c.jumps + c.smooth);
  }
  return on_edge_[a] || on_edge_[b];  // next to an edge, only links the image confirms
}

}  // namespace affordance::core::scene_internal
