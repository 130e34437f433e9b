#pragma once
// The q-quantile (0..1) of a set of values by partial sorting: the value at index
// floor(q * (n - 1)) of the sorted values, 0 for none. Reorders `values`.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace affordance::core {

inline float Quantile(std::vector<float>& values, float q) {
  if (values.empty()) return 0;
  const auto k = static_cast<std::size_t>(q * static_cast<float>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace affordance::core
