#include "semloc/io/pose_lookup.h"

#include <algorithm>
#include <initializer_list>

#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

std::string bareName(const std::string& name) { return fs::path(name).filename().string(); }

}  // namespace

// The pose at time t of a time-sorted trajectory: exact, else interpolated between the two
// neighbours; nullopt outside the trajectory.
std::optional<Rigid3> interpolatePose(const Trajectory& traj, int64_t t) {
  auto it = std::lower_bound(traj.begin(), traj.end(), t,
                             [](const StampedPose& p, int64_t v) { return p.timestamp_ns < v; });
  if (it != traj.end() && it->timestamp_ns == t) return it->T_world_cam;
  if (it == traj.begin() || it == traj.end()) return std::nullopt;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double s = static_cast<double>(t - a.timestamp_ns) /
                   static_cast<double>(b.timestamp_ns - a.timestamp_ns);
  const Eigen::Quaterniond qa(a.T_world_cam.linear()), qb(b.T_world_cam.linear());
  const Eigen::Vector3d p = (1 - s) * a.T_world_cam.translation() + s * b.T_world_cam.translation();
  return makeRigid(qa.slerp(s, qb).normalized(), p);
}

PoseLookup::PoseLookup(const fs::path& poses, PoseLookupOptions options)
    : source_(poses.string()), options_(options), trajectory_(looksLikeTrajectory(poses)) {
  if (trajectory_) {
    Trajectory traj = readTrajectory(poses);
    if (options_.interpolate) {
      sorted_ = std::move(traj);
      std::sort(sorted_.begin(), sorted_.end(), [](const StampedPose& a, const StampedPose& b) {
        return a.timestamp_ns < b.timestamp_ns;
      });
    } else {
      for (const auto& p : traj) by_time_[p.timestamp_ns] = p.T_world_cam;
    }
  } else if (options_.index_bare_pose_names) {
    for (const auto& [name, T] : readNamedPoses(poses)) {
      by_name_[name] = T;
      by_name_[bareName(name)] = T;
    }
  } else {
    by_name_ = readNamedPoses(poses);
  }
}

void PoseLookup::addImageList(const fs::path& list) {
  for (const auto& [t, name] : readImageList(list)) {
    time_of_[name] = t;
    time_of_[bareName(name)] = t;
  }
}

std::optional<Rigid3> PoseLookup::findNamed(const std::string& name) const {
  for (const auto& key : {name, bareName(name)})
    if (auto it = by_name_.find(key); it != by_name_.end()) return it->second;
  return std::nullopt;
}

std::optional<Rigid3> PoseLookup::find(const std::string& name) const {
  if (!trajectory_) return findNamed(name);
  std::optional<int64_t> t;
  for (const auto& key : {name, bareName(name)})  // the bare name's time wins when both are listed
    if (auto it = time_of_.find(key); it != time_of_.end()) t = it->second;
  if (!t) {
    try {
      t = parseTimestamp(fs::path(name).stem().string());
    } catch (const InputError&) {
    }
  }
  if (!t) return std::nullopt;
  return at(*t);
}

std::optional<Rigid3> PoseLookup::at(int64_t t) const {
  if (options_.interpolate) return interpolatePose(sorted_, t);
  if (auto it = by_time_.find(t); it != by_time_.end()) return it->second;
  return std::nullopt;
}

}  // namespace semloc
