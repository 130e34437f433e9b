#include "core/descriptor/descriptor_matrix.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/descriptor/descriptor_layout.h"

namespace affordance::core {
namespace {

using namespace descriptor_layout;
constexpr std::size_t kLanes = DescriptorMatrix::kLanes;
constexpr std::size_t kBlockFloats = kLanes * kDescriptorLength;

// Per lane: the L1 sum over components [begin, end) of |query - row|, in component order.
void BlockL1(const float* block, const float* query, int begin, int end, float* sums) {
  for (std::size_t l = 0; l < kLanes; ++l) sums[l] = 0.f;
  for (int j = begin; j < end; ++j) {
    const float* column = block + std::size_t(j) * kLanes;
    const float q = query[j];
    for (std::size_t l = 0; l < kLanes; ++l) sums[l] += std::abs(q - column[l]);
  }
}

}  // namespace

float& DescriptorMatrix::At(std::size_t row, int component) {
  return values_[(row / kLanes) * kBlockFloats + std::size_t(component) * kLanes + row % kLanes];
}

void DescriptorMatrix::Append(const std::vector<float>& descriptor) {
  if (rows_ % kLanes == 0) values_.resize(values_.size() + kBlockFloats, 0.f);
  const bool valid = descriptor.size() == std::size_t(kDescriptorLength);
  for (int j = 0; j < kDescriptorLength; ++j) At(rows_, j) = valid ? descriptor[j] : 0.f;
  valid_.push_back(valid);
  ++rows_;
}

void DescriptorMatrix::Erase(std::size_t row) {
  for (std::size_t r = row; r + 1 < rows_; ++r)
    for (int j = 0; j < kDescriptorLength; ++j) At(r, j) = At(r + 1, j);
  valid_.erase(valid_.begin() + static_cast<std::ptrdiff_t>(row));
  --rows_;
  if (rows_ % kLanes == 0) values_.resize(values_.size() - kBlockFloats);
}

namespace {

// The loop every distance kind shares: for each block of kLanes rows in [begin_block,
// end_block), `block_distances(block, lane_out)` writes the block's kLanes distances to
// lane_out; rows marked invalid, and every row for a query of the wrong length, are infinitely
// far.
template <typename BlockDistances>
void ForEachBlock(const float* values, const std::uint8_t* valid, std::size_t rows,
                  bool query_valid, std::size_t begin_block, std::size_t end_block, float* out,
                  BlockDistances block_distances) {
  const float inf = std::numeric_limits<float>::infinity();
  float lane_out[kLanes];
  for (std::size_t b = begin_block; b < end_block; ++b) {
    const std::size_t first = b * kLanes;
    const std::size_t lanes = std::min(kLanes, rows - first);
    if (!query_valid) {
      for (std::size_t l = 0; l < lanes; ++l) out[first + l] = inf;
      continue;
    }
    block_distances(values + b * kBlockFloats, lane_out);
    for (std::size_t l = 0; l < lanes; ++l) out[first + l] = valid[first + l] ? lane_out[l] : inf;
  }
}

}  // namespace

void DescriptorMatrix::Distances(const std::vector<float>& query, std::size_t begin_block,
                                 std::size_t end_block, float* out) const {
  const float* q = query.data();
  ForEachBlock(
      values_.data(), valid_.data(), rows_, query.size() == std::size_t(kDescriptorLength),
      begin_block, end_block, out, [q](const float* block, float* lane_out) {
        float scale[kLanes], d2[kLanes], normal_pair[kLanes], variation[kLanes], axis[kLanes];
        BlockL1(block, q, kScaleBegin, kScaleEnd, scale);
        BlockL1(block, q, kD2Begin, kD2End, d2);
        BlockL1(block, q, kNormalPairBegin, kNormalPairEnd, normal_pair);
        BlockL1(block, q, kVariationBegin, kVariationEnd, variation);
        BlockL1(block, q, kAxisBegin, kAxisEnd, axis);
        for (std::size_t l = 0; l < kLanes; ++l)
          lane_out[l] = WeightedDistance(scale[l], d2[l], normal_pair[l], variation[l], axis[l]);
      });
}

void DescriptorMatrix::SurfaceDistances(const std::vector<float>& query, float* out) const {
  const float* q = query.data();
  ForEachBlock(values_.data(), valid_.data(), rows_, query.size() == std::size_t(kDescriptorLength),
               0, blocks(), out, [q](const float* block, float* lane_out) {
                 float normal_pair[kLanes], variation[kLanes];
                 BlockL1(block, q, kNormalPairBegin, kNormalPairEnd, normal_pair);
                 BlockL1(block, q, kVariationBegin, kVariationEnd, variation);
                 for (std::size_t l = 0; l < kLanes; ++l)
                   lane_out[l] = WeightedSurfaceDistance(normal_pair[l], variation[l]);
               });
}

}  // namespace affordance::core
