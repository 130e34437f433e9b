#pragma once
// Stable least-significant-digit radix sort of (key, value) pairs by key: equal keys keep their
// input order, so the result equals std::stable_sort by key (and std::sort of the pairs when the
// values of equal keys arrive ascending). O(n) per 11-bit digit of the largest key; digits above
// it and digits every key shares are skipped.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace affordance::core {

struct KeyedIndex {
  std::uint64_t key;
  std::uint32_t value;
};

// Sorts *items by key, stably. *scratch is resized to items->size() and its contents are undefined
// afterwards (passing the same scratch across calls saves the allocation).
inline void StableRadixSortByKey(std::vector<KeyedIndex>* items, std::vector<KeyedIndex>* scratch) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
  const std::size_t n = items->size();
  if (n < 2) return;
  std::uint64_t max_key = 0;
  for (const KeyedIndex& item : *items) max_key |= item.key;
  int digits = 0;
  while (digits * kDigitBits < 64 && (max_key >> (digits * kDigitBits)) != 0) ++digits;
  scratch->resize(n);
  std::vector<KeyedIndex>* from = items;
  std::vector<KeyedIndex>* to = scratch;
  std::array<std::size_t, kBuckets> start;
  for (int d = 0; d < digits; ++d) {
    const int shift = d * kDigitBits;
    start.fill(0);
    for (const KeyedIndex& item : *from) ++start[(item.key >> shift) & (kBuckets - 1)];
    bool one_bucket = false;
    std::size_t sum = 0;
    for (std::size_t& count : start) {
      if (count == n) one_bucket = true;
      const std::size_t c = count;
      count = sum;
      sum += c;
    }
    if (one_bucket) continue;  // every key shares this digit: the order stands
    KeyedIndex* out = to->data();
    for (const KeyedIndex& item : *from) out[start[(item.key >> shift) & (kBuckets - 1)]++] = item;
    std::swap(from, to);
  }
  if (from != items) items->swap(*from);
}

}  // namespace affordance::core
