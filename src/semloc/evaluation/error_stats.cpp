#include "semloc/evaluation/error_stats.h"

#include <algorithm>
#include <cmath>

#include "semloc/util/statistics.h"

namespace semloc {

ErrorStats ErrorStats::of(std::vector<double> v) {
  ErrorStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  s.min = v.front();
  s.max = v.back();
  s.median = semloc::median(v);
  double sum = 0, sq = 0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sq / n);
  double var = 0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(var / n);
  return s;
}

nlohmann::json ErrorStats::toJson() const {
  return {{"count", count}, {"max", max}, {"median", median}, {"rmse", rmse},
          {"mean", mean},   {"std", std}, {"min", min}};
}

}  // namespace semloc
