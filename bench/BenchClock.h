#pragma once
// CPU time of the calling thread (what a shared machine disturbs least) and
// medians, for the bench programs. No pass/fail: they print figures.

#include <algorithm>
#include <ctime>
#include <vector>

namespace primservo::bench {

/// Thread CPU time, microseconds.
inline double cpuMicroseconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

inline double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

}  // namespace primservo::bench
