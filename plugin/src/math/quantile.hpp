#pragma once
// A sample's quantile, by the lower rank: the k-th smallest value with
// k = floor(q (n - 1)), q clamped to [0, 1]; 0 for an empty sample. Takes a
// copy (nth_element reorders it).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace pdtrack {

template <class T>
double quantile(std::vector<T> values, double q) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return static_cast<double>(values[k]);
}

}  // namespace pdtrack
