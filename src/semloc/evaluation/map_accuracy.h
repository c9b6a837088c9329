#pragma once

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "semloc/map/sparse_map.h"

namespace semloc {

// How well a map's landmarks fit a known scene (issue 5's check on a synthetic mapping session).
struct LandmarkAccuracy {
  size_t landmarks = 0, observations = 0;
  double median_distance_m = 0, p90_distance_m = 0;
  double within_3cm = 0;                       // share of landmarks within 3 cm of the true surface
  double median_reprojection_px = 0;           // over all observations, with the map's poses
  double median_landmark_reprojection_px = 0;  // of the per-landmark means stored in the map

  nlohmann::json toJson() const;
  std::string toText() const;
};

// `distance(p)`: distance (metres) from a world point to the true scene surface (e.g.
// distanceToSurface of the synthetic world).
LandmarkAccuracy evaluateLandmarks(const SparseMap& map,
                                   const std::function<double(const Eigen::Vector3d&)>& distance);

}  // namespace semloc
