#pragma once
// Timing for the plain (non-Google-Benchmark) reports: the median of 7 timed batches.
#include <algorithm>
#include <chrono>
#include <vector>

namespace grft::bench {

/// Median over 7 batches of the time per call of f (ns), each batch `reps` calls.
template <class F>
double median_ns(F&& f, int reps) {
  std::vector<double> t;
  for (int r = 0; r < 7; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) f();
    const auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / reps);
  }
  std::sort(t.begin(), t.end());
  return t[3];
}

}  // namespace grft::bench
