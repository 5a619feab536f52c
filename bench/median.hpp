// The median the benchmarks print (the upper one of an even count), of a copy.
#pragma once

#include <algorithm>
#include <vector>

namespace ridges::bench {

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace ridges::bench
