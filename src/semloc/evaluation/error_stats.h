#pragma once

#include <nlohmann/json.hpp>
#include <vector>

namespace semloc {

// max, median, RMSE (the paper's), also mean, std and min; zeros when count == 0.
struct ErrorStats {
  int count = 0;
  double max = 0, median = 0, rmse = 0, mean = 0, std = 0, min = 0;
  static ErrorStats of(std::vector<double> values);
  nlohmann::json toJson() const;
};

}  // namespace semloc
