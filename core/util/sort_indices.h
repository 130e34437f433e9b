#pragma once
// Sorting indices below a known bound: distinct indices are marked in a bitmap of the bound and
// read back in order, O(n + bound / 64) instead of O(n log n) (a scene object's pixels among a
// frame's). With a repeated index the bitmap would lose it, and with fewer than bound / 1024
// indices its scan would cost more than the sort saves: then std::sort. The result is always that
// of std::sort.
#include <algorithm>
#include <bitset>
#include <cstdint>
#include <vector>

namespace affordance::core {

// Every element of *indices must be < bound.
inline void SortIndices(std::vector<std::uint32_t>* indices, std::size_t bound) {
  if (indices->size() < bound / 1024) {
    std::sort(indices->begin(), indices->end());
    return;
  }
  std::vector<std::uint64_t> bits((bound + 63) / 64, 0);
  for (std::uint32_t i : *indices) bits[i >> 6] |= std::uint64_t{1} << (i & 63);
  std::size_t marked = 0;
  for (std::uint64_t word : bits) marked += std::bitset<64>(word).count();
  if (marked != indices->size()) {  // repeated indices
    std::sort(indices->begin(), indices->end());
    return;
  }
  std::size_t out = 0;
  for (std::size_t w = 0; w < bits.size(); ++w) {
    for (std::uint64_t word = bits[w]; word != 0; word &= word - 1) {
      (*indices)[out++] = static_cast<std::uint32_t>(w * 64 + __builtin_ctzll(word));
    }
  }
}

}  // namespace affordance::core
