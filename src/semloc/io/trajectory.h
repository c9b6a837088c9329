#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "semloc/geometry/pose.h"

namespace semloc {

// A pose with its timestamp (integer nanoseconds, as the Astrobee dataset).
struct StampedPose {
  int64_t timestamp_ns = 0;
  Rigid3 T_world_cam = Rigid3::Identity();
};
using Trajectory = std::vector<StampedPose>;

// Parses a timestamp: an integer is nanoseconds; a number with a decimal point is TUM seconds.
// Throws InputError (message without file name; callers add it).
int64_t parseTimestamp(const std::string& token);

// Reads "timestamp tx ty tz qx qy qz qw" lines ('#' comments and blank lines skipped).
// Throws InputError naming the file and line on bad numbers, NaN, or a zero quaternion.
Trajectory readTrajectory(const std::filesystem::path& path);
// Writes integer-nanosecond timestamps, full precision, atomically.
void writeTrajectory(const std::filesystem::path& path, const Trajectory& trajectory);

// Reads "name tx ty tz qx qy qz qw" lines (per-image poses).
std::map<std::string, Rigid3> readNamedPoses(const std::filesystem::path& path);

// Reads a `gray.txt`-style list: "timestamp path" per line.
std::vector<std::pair<int64_t, std::string>> readImageList(const std::filesystem::path& path);

// True when the file's first data line starts with a timestamp (a number) rather than a name.
bool looksLikeTrajectory(const std::filesystem::path& path);

}  // namespace semloc
