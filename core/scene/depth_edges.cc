#include "core/scene/depth_edges.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/scene/scene_threads.h"

namespace affordance::core::scene_internal {
DepthEdges::DepthEdges(const Cloud& cloud, const std::vector<std::uint32_t>& pixel_voxel,
                       std::size_t voxels, const DepthEdgeOptions& options)
    : options_(options),
      scale_(options.sigmas * options.axial_sigma_at_1m_m),
      on_edge_(voxels, false),
      offsets_(voxels + 1, 0) {
  const std::size_t w = cloud.width, h = cloud.height;
  if (!cloud.organized() || pixel_voxel.size() != w * h) return;
  // Two passes over the pixel pairs between different voxels, the rows in two blocks on the two
  // cores: count them per lower voxel and block, then file (higher voxel, jump flag) under it,
  // each block after the blocks before it; each voxel's short list is then sorted and counted
  // (so the lists are the same whatever the blocks).
  const auto each_pair = [&](std::size_t rows_begin, std::size_t rows_end, const auto& use) {
    for (std::size_t y = rows_begin; y < rows_end; ++y) {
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
  const std::size_t blocks = h < 64 ? 1 : kSceneThreads;
  const auto rows = [&](std::size_t block) {
    return std::pair(h * block / blocks, h * (block + 1) / blocks);
  };
  std::vector<std::vector<std::uint32_t>> counted(blocks, std::vector<std::uint32_t>(voxels, 0));
  ParallelFor(blocks, kSceneThreads, [&](std::size_t block) {
    std::vector<std::uint32_t>& count = counted[block];
    const auto [begin, end] = rows(block);
    each_pair(begin, end,
              [&](std::size_t, std::size_t, std::uint32_t lo, std::uint32_t) { ++count[lo]; });
  });
  std::vector<std::vector<std::uint32_t>> fill(blocks, std::vector<std::uint32_t>(voxels));
  for (std::size_t v = 0; v < voxels; ++v) {
    std::uint32_t at = offsets_[v];
    for (std::size_t block = 0; block < blocks; ++block) {
      fill[block][v] = at;
      at += counted[block][v];
    }
    offsets_[v + 1] = at;
  }
  std::vector<std::uint64_t> filed(offsets_[voxels]);
  std::vector<std::vector<char>> jumping(blocks, std::vector<char>(voxels, 0));
  ParallelFor(blocks, kSceneThreads, [&](std::size_t block) {
    std::vector<std::uint32_t>& next = fill[block];
    std::vector<char>& edge = jumping[block];
    const auto [begin, end] = rows(block);
    each_pair(begin, end, [&](std::size_t p, std::size_t q, std::uint32_t lo, std::uint32_t hi) {
      const float zp = cloud.points[p].z(), zq = cloud.points[q].z();
      const bool jump = std::abs(zp - zq) > Threshold(std::min(zp, zq));
      if (jump) edge[lo] = edge[hi] = 1;
      filed[next[lo]++] = (std::uint64_t{hi} << 1) | (jump ? 1u : 0u);
    });
  });
  for (std::size_t v = 0; v < voxels; ++v) {
    for (std::size_t block = 0; block < blocks; ++block)
      on_edge_[v] = on_edge_[v] || jumping[block][v] != 0;
  }
  ForBlocks(voxels, 4096, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v)
      std::sort(filed.begin() + offsets_[v], filed.begin() + offsets_[v + 1]);
  });
  // Compress every voxel's list to one entry per neighbouring voxel.
  std::uint32_t out = 0;
  for (std::size_t v = 0; v < voxels; ++v) {
    const auto begin = filed.begin() + offsets_[v], end = filed.begin() + offsets_[v + 1];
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
