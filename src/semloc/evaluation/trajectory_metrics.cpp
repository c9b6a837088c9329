#include "semloc/evaluation/trajectory_metrics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "semloc/util/error.h"

namespace semloc {

Alignment alignmentFromName(const std::string& name) {
  if (name == "none") return Alignment::kNone;
  if (name == "se3") return Alignment::kSe3;
  if (name == "sim3") return Alignment::kSim3;
  throw OptionError("unknown alignment '" + name + "' (expected none, se3 or sim3)");
}

std::string alignmentName(Alignment a) {
  switch (a) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kSim3:
      return "sim3";
  }
  return "?";
}

void TrajectoryEvalOptions::Check() const {
  require(max_time_diff_ns >= 0, "evaluation: time tolerance must be >= 0");
  require(success_position_m > 0 && success_rotation_deg > 0,
          "evaluation: success bounds must be > 0");
}

namespace {

void requireFinitePoses(const Trajectory& estimate, const Trajectory& groundtruth) {
  if (groundtruth.empty()) throw InputError("evaluation: the ground truth is empty");
  for (const auto* traj : {&estimate, &groundtruth})
    for (const auto& p : *traj)
      if (!p.T_world_cam.matrix().allFinite())
        throw InputError("evaluation: non-finite pose at timestamp " +
                         std::to_string(p.timestamp_ns));
}

// Ground-truth frames in time order (ties: file order).
std::vector<size_t> timeOrder(const Trajectory& groundtruth) {
  std::vector<size_t> order(groundtruth.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return groundtruth[a].timestamp_ns < groundtruth[b].timestamp_ns;
  });
  return order;
}

// Association: each ground-truth frame (in time order) takes the nearest unused estimate within
// the tolerance. Returns the estimate index per ground-truth frame, -1 none.
std::vector<long> associate(const Trajectory& estimate, const Trajectory& groundtruth,
                            const std::vector<size_t>& gt_order, int64_t tolerance_ns) {
  std::multimap<int64_t, size_t> by_time;
  for (size_t i = 0; i < estimate.size(); ++i) by_time.emplace(estimate[i].timestamp_ns, i);
  std::vector<long> match(groundtruth.size(), -1);
  for (size_t g : gt_order) {
    const int64_t t = groundtruth[g].timestamp_ns;
    auto best = by_time.end();
    int64_t best_dt = tolerance_ns + 1;
    for (auto it = by_time.lower_bound(t - tolerance_ns);
         it != by_time.end() && it->first <= t + tolerance_ns; ++it) {
      const int64_t dt = std::llabs(it->first - t);
      if (dt < best_dt) {
        best_dt = dt;
        best = it;
      }
    }
    if (best != by_time.end()) {
      match[g] = static_cast<long>(best->second);
      by_time.erase(best);
    }
  }
  return match;
}

// The optional alignment of the estimate onto the ground truth (camera centres), identity for
// Alignment::kNone.
Eigen::Matrix4d alignment(const Trajectory& estimate, const Trajectory& groundtruth,
                          const std::vector<long>& match, Alignment align) {
  if (align == Alignment::kNone) return Eigen::Matrix4d::Identity();
  std::vector<size_t> pairs;
  for (size_t g = 0; g < groundtruth.size(); ++g)
    if (match[g] >= 0) pairs.push_back(g);
  if (pairs.empty()) return Eigen::Matrix4d::Identity();  // nothing localized: nothing to align
  if (pairs.size() < 3)
    throw InputError("evaluation: alignment needs at least 3 associated frames");
  Eigen::Matrix3Xd src(3, pairs.size()), dst(3, pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    src.col(k) = estimate[match[pairs[k]]].T_world_cam.translation();
    dst.col(k) = groundtruth[pairs[k]].T_world_cam.translation();
  }
  return Eigen::umeyama(src, dst, align == Alignment::kSim3);
}

// The error of an aligned estimate against its ground-truth frame.
FrameError frameError(const Rigid3& E, const StampedPose& G, const Eigen::Matrix4d& A,
                      const Eigen::Matrix3d& A_rot, const TrajectoryEvalOptions& options) {
  FrameError f;
  f.timestamp_ns = G.timestamp_ns;
  const Eigen::Vector3d c = A.topLeftCorner<3, 3>() * E.translation() + A.topRightCorner<3, 1>();
  const Eigen::Matrix3d R = A_rot * E.linear();
  f.estimated = true;
  f.position_m = (c - G.T_world_cam.translation()).norm();
  f.rotation_deg = rotationErrorDeg(R, G.T_world_cam.linear());
  // "Within" the bounds, inclusive; the 1e-9 absorbs rounding, so that a rotation of
  // exactly 5 deg counts as within 5 deg.
  f.success = f.position_m <= options.success_position_m + 1e-9 &&
              f.rotation_deg <= options.success_rotation_deg + 1e-9;
  return f;
}

}  // namespace

TrajectoryEvaluation evaluateTrajectory(const Trajectory& estimate, const Trajectory& groundtruth,
                                        const TrajectoryEvalOptions& options) {
  options.Check();
  requireFinitePoses(estimate, groundtruth);
  TrajectoryEvaluation ev;
  ev.groundtruth_frames = static_cast<int>(groundtruth.size());
  ev.estimated_frames = static_cast<int>(estimate.size());
  const std::vector<size_t> gt_order = timeOrder(groundtruth);
  const std::vector<long> match =
      associate(estimate, groundtruth, gt_order, options.max_time_diff_ns);
  const Eigen::Matrix4d A = alignment(estimate, groundtruth, match, options.align);
  ev.alignment = A;
  ev.alignment_scale = std::cbrt(A.topLeftCorner<3, 3>().determinant());
  const Eigen::Matrix3d A_rot = A.topLeftCorner<3, 3>() / ev.alignment_scale;
  std::vector<double> ape, are;
  for (size_t g : gt_order) {
    if (match[g] < 0) {
      ++ev.missing;
      FrameError f;
      f.timestamp_ns = groundtruth[g].timestamp_ns;
      ev.frames.push_back(f);
      continue;
    }
    const FrameError f =
        frameError(estimate[match[g]].T_world_cam, groundtruth[g], A, A_rot, options);
    ape.push_back(f.position_m);
    are.push_back(f.rotation_deg);
    ++ev.associated;
    ev.successes += f.success;
    ev.frames.push_back(f);
  }
  ev.ape_m = ErrorStats::of(ape);
  ev.are_deg = ErrorStats::of(are);
  ev.success_rate = static_cast<double>(ev.successes) / ev.groundtruth_frames;
  return ev;
}

nlohmann::json TrajectoryEvaluation::toJson() const {
  nlohmann::json align = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    align.push_back({alignment(r, 0), alignment(r, 1), alignment(r, 2), alignment(r, 3)});
  return {{"groundtruth_frames", groundtruth_frames},
          {"estimated_frames", estimated_frames},
          {"associated", associated},
          {"missing", missing},
          {"successes", successes},
          {"success_rate", success_rate},
          {"ape_m", ape_m.toJson()},
          {"are_deg", are_deg.toJson()},
          {"alignment", align},
          {"alignment_scale", alignment_scale}};
}

std::string TrajectoryEvaluation::toText() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4);
  o << "frames: ground truth " << groundtruth_frames << ", estimated " << estimated_frames
    << ", associated " << associated << ", missing " << missing << "\n";
  if (associated == 0) {
    o << (estimated_frames == 0 ? "nothing was localized: the estimate has no poses\n"
                                : "nothing was localized: no estimated pose lies at a ground-truth "
                                  "time\n");
    o << "success rate: 0 of " << groundtruth_frames << " frames\n";
    return o.str();
  }
  o << "          max       median    rmse      mean      std       min\n";
  for (const auto& [name, s] :
       {std::pair<const char*, const ErrorStats&>{"APE m  ", ape_m}, {"ARE deg", are_deg}}) {
    o << name << "   " << std::setw(9) << s.max << " " << std::setw(9) << s.median << " "
      << std::setw(9) << s.rmse << " " << std::setw(9) << s.mean << " " << std::setw(9) << s.std
      << " " << std::setw(9) << s.min << "\n";
  }
  o << std::setprecision(3) << "success rate: " << success_rate << "\n";
  return o.str();
}

std::string TrajectoryEvaluation::framesCsv() const {
  std::ostringstream o;
  o << std::setprecision(10);
  o << "timestamp_ns,estimated,position_error_m,rotation_error_deg,success\n";
  for (const auto& f : frames) {
    o << f.timestamp_ns << ',' << int(f.estimated) << ',';
    if (f.estimated)
      o << f.position_m << ',' << f.rotation_deg;
    else
      o << "nan,nan";
    o << ',' << int(f.success) << '\n';
  }
  return o.str();
}

}  // namespace semloc
