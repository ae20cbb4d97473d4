#pragma once
// Timing for the plain (non-Google-Benchmark) reports: the median of kRuns timed batches, and
// the machine string each CSV row carries.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace grft::bench {

/// Timed batches per median.
inline constexpr int kRuns = 7;

/// Median over kRuns batches of the time per call of f (ns), each batch `reps` calls.
template <class F>
double median_ns(F&& f, int reps) {
  std::vector<double> t;
  for (int r = 0; r < kRuns; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) f();
    const auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / reps);
  }
  std::sort(t.begin(), t.end());
  return t[kRuns / 2];
}

/// "<CPU model> x<hardware threads>" from /proc/cpuinfo (commas removed: it is a CSV field).
inline std::string machine() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) model = line.substr(c + 2);
      break;
    }
  model.erase(std::remove(model.begin(), model.end(), ','), model.end());
  return model + " x" + std::to_string(std::thread::hardware_concurrency());
}

}  // namespace grft::bench
