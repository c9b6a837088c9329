#pragma once
// Timing for the feature benchmarks (bench_surf, bench_xfeat): medians of N runs of a function,
// as the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID, which a busy shared machine disturbs
// much less than wall time) and as wall time.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <functional>
#include <vector>

namespace semloc::bench {

struct Timing {
  double ms = 0;       // median thread CPU time
  double wall_ms = 0;  // median wall time
  size_t count = 0;    // what the function returned (keypoints, matches) on its last run
};

inline double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// One warm-up call (first-call allocations), then `runs` timed calls.
inline Timing medianTime(int runs, const std::function<size_t()>& f) {
  std::vector<double> t, w;
  size_t n = f();
  for (int r = 0; r < runs; ++r) {
    const double c0 = cpuMs();
    const auto a = std::chrono::steady_clock::now();
    n = f();
    const auto b = std::chrono::steady_clock::now();
    t.push_back(cpuMs() - c0);
    w.push_back(std::chrono::duration<double, std::milli>(b - a).count());
  }
  std::sort(t.begin(), t.end());
  std::sort(w.begin(), w.end());
  return {t[t.size() / 2], w[w.size() / 2], n};
}

}  // namespace semloc::bench
