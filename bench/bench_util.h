// Small helpers the benchmark programs share.
#pragma once

#include <algorithm>
#include <vector>

namespace betty::bench {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

}  // namespace betty::bench
