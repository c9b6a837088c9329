#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/evaluation/error_stats.h"
#include "semloc/io/trajectory.h"

namespace semloc {

enum class Alignment { kNone, kSe3, kSim3 };
Alignment alignmentFromName(const std::string& name);  // none | se3 | sim3; throws OptionError
std::string alignmentName(Alignment a);

struct TrajectoryEvalOptions {
  int64_t max_time_diff_ns = 10'000'000;  // association tolerance (nearest within 10 ms)
  Alignment align = Alignment::kNone;     // map and ground truth share a frame by default
  double success_position_m = 0.3;        // the paper's success bounds
  double success_rotation_deg = 5.0;

  void Check() const;
};

struct FrameError {
  int64_t timestamp_ns = 0;  // ground-truth timestamp
  bool estimated = false;    // an estimate was associated
  double position_m = 0;     // APE: distance between camera centres
  double rotation_deg = 0;   // ARE: angle of the relative rotation (evo's angle_deg)
  bool success = false;      // within both bounds (inclusive)
};

struct TrajectoryEvaluation {
  int groundtruth_frames = 0;
  int estimated_frames = 0;  // estimate lines
  int associated = 0;        // ground-truth frames with an estimate
  int missing = 0;           // ground-truth frames without one (counted as failures)
  int successes = 0;
  double success_rate = 0;                                  // successes / groundtruth_frames
  ErrorStats ape_m, are_deg;                                // over associated frames
  Eigen::Matrix4d alignment = Eigen::Matrix4d::Identity();  // applied to the estimate
  double alignment_scale = 1.0;
  std::vector<FrameError> frames;  // one per ground-truth frame, in time order

  nlohmann::json toJson() const;
  std::string toText() const;
  std::string framesCsv() const;
};

// Associates each ground-truth frame with the nearest estimate within the tolerance (each
// estimate used once), optionally aligns (Umeyama), and computes APE/ARE and the success rate.
// Throws InputError on an empty ground truth or non-finite poses.
TrajectoryEvaluation evaluateTrajectory(const Trajectory& estimate, const Trajectory& groundtruth,
                                        const TrajectoryEvalOptions& options = {});

}  // namespace semloc
