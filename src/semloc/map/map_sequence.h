#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/geometry/pose.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// Where a mapping sequence comes from. With only `dir`, the Astrobee dataset layout:
//   dir/gray.txt ("timestamp_ns gray/<ts>.png"), dir/groundtruth.txt (TUM, camera-to-world),
//   dir/undistorted_calib.txt, dir/detections.json (optional).
// Otherwise any images with a pose file and a camera file: `images` (a folder: every .png/.jpg
// in name order, or an image list like gray.txt), `poses` (a TUM trajectory matched by the
// list's timestamps, or "name tx ty tz qx qy qz qw" lines), `camera`.
struct SequenceSource {
  std::filesystem::path dir;
  std::optional<std::filesystem::path> images, poses, camera, detections;
};

struct SequenceImage {
  std::string name;  // key as listed (detections and map frames use it)
  std::filesystem::path path;
  int64_t timestamp_ns = 0;
  Rigid3 T_world_cam = Rigid3::Identity();
};

struct MapSequence {
  std::vector<SequenceImage> images;
  Camera camera;
  std::string camera_source;
  std::optional<DetectionSet> detections;
  std::string detections_source;
};

// Loads the list, the poses (exact timestamp, else interpolated between neighbours), the camera
// and the detections. Throws InputError naming the file.
MapSequence loadMapSequence(const SequenceSource& source);

}  // namespace semloc
