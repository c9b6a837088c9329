#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "semloc/geometry/pose.h"
#include "semloc/io/trajectory.h"

namespace semloc {

// How a PoseLookup matches images to poses (each caller keeps the rules it always had).
struct PoseLookupOptions {
  // Named poses: also key each pose by its bare file name ("gray/1.png" answers "1.png").
  bool index_bare_pose_names = false;
  // Trajectories: a time between two poses gets the interpolated pose (slerp, linear position);
  // otherwise only an exact timestamp has one.
  bool interpolate = false;
};

// The pose at time t of a time-sorted trajectory: exact, else interpolated between the two
// neighbours (slerp, linear position); nullopt outside the trajectory.
std::optional<Rigid3> interpolatePose(const Trajectory& sorted, int64_t t);

// Ground-truth poses by image name or timestamp, from a pose file: a TUM trajectory
// ("timestamp tx ty tz qx qy qz qw") or named poses ("name tx ty tz qx qy qz qw").
class PoseLookup {
 public:
  // Reads the file (looksLikeTrajectory decides the kind). Throws InputError naming the file.
  explicit PoseLookup(const std::filesystem::path& poses, PoseLookupOptions options = {});

  bool isTrajectory() const { return trajectory_; }
  const std::string& source() const { return source_; }

  // Image timestamps by name for find() on a trajectory: a gray.txt-style list ("timestamp
  // path"), each image keyed by its listed name and its bare file name (later lines win).
  void addImageList(const std::filesystem::path& list);

  // Named poses: the exact name, else its bare file name. Trajectories: the image's timestamp
  // (listed name, else bare name, from addImageList; else the file stem parsed as a timestamp),
  // then at(). nullopt when there is none.
  std::optional<Rigid3> find(const std::string& name) const;

  // Trajectories: the pose at time t (see PoseLookupOptions::interpolate); nullopt before the
  // first or after the last pose, or without interpolation when no pose has that timestamp.
  std::optional<Rigid3> at(int64_t t) const;

 private:
  std::optional<Rigid3> findNamed(const std::string& name) const;

  std::string source_;
  PoseLookupOptions options_;
  bool trajectory_ = false;
  Trajectory sorted_;                      // interpolation: sorted by time
  std::map<int64_t, Rigid3> by_time_;      // exact time: the last pose of each timestamp
  std::map<std::string, Rigid3> by_name_;  // named poses
  std::map<std::string, int64_t> time_of_;
};

}  // namespace semloc
