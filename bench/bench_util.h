// bench/bench_util.h — small helpers shared by the benchmark programs.
#pragma once
#include <algorithm>
#include <chrono>
#include <vector>

namespace ishape::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The median (upper middle for an even count) of the values.
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace ishape::bench
