#pragma once
// Every stored descriptor in one contiguous matrix, for the cascade's shortlist: the distance
// of a query to all of them in one pass over memory, with DescriptorDistance's values bit for
// bit. Rows sit in blocks of kLanes: a block stores component j of its kLanes rows side by side,
// so one loop computes kLanes distances at once while each lane sums in DescriptorDistance's
// order. 4 bytes per component and row (196 bytes a row), no per-row allocation.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace affordance::core {

class DescriptorMatrix {
 public:
  static constexpr std::size_t kLanes = 8;

  // Appends a row. A descriptor of another length than the layout's is kept as invalid: its
  // distance is infinity, as DescriptorDistance gives.
  void Append(const std::vector<float>& descriptor);
  // Removes row `row`; the rows after it move up by one. row < size().
  void Erase(std::size_t row);
  std::size_t size() const { return rows_; }
  std::size_t blocks() const { return (rows_ + kLanes - 1) / kLanes; }

  // DescriptorDistance(query, row) of every row of blocks [begin_block, end_block), into
  // out[row] (out holds at least size() floats). Safe to call concurrently on disjoint blocks.
  void Distances(const std::vector<float>& query, std::size_t begin_block, std::size_t end_block,
                 float* out) const;
  // SurfaceDescriptorDistance(query, row) of every row, into out[row], with its values bit for
  // bit (infinity for an invalid row or query).
  void SurfaceDistances(const std::vector<float>& query, float* out) const;

  std::size_t HeapBytes() const { return values_.capacity() * sizeof(float) + valid_.capacity(); }

 private:
  float& At(std::size_t row, int component);
  std::vector<float> values_;  // block-major: [block][component][lane]
  std::vector<std::uint8_t> valid_;
  std::size_t rows_ = 0;
};

}  // namespace affordance::core
