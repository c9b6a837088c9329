#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/io/trajectory.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// Reads one sequence folder of the Astrobee ISS dataset's processed layout (what `semloc synth`
// writes): gray.txt (timestamp gray/<ts>.png), gray/ and/or gray_raw/ images, groundtruth.txt,
// distorted_calib.txt / undistorted_calib.txt, detections.json (optional), changes.json
// (synthetic only, not read here).
struct SequenceReadOptions {
  std::string image_folder = "gray";  // "gray" (undistorted) or "gray_raw" (as the camera sees)
  std::string detections_file = "detections.json";  // relative to the folder; "" = none
  bool require_groundtruth = false;
};

struct SequenceFrame {
  int64_t timestamp_ns = 0;
  std::string key;                    // detections key, e.g. "gray/1500000000000000000.png"
  std::filesystem::path image;        // absolute path of the image
  std::optional<Rigid3> T_world_cam;  // ground truth when groundtruth.txt has the timestamp
};

struct SequenceData {
  std::filesystem::path dir;
  std::string name;
  std::vector<SequenceFrame> frames;
  std::optional<Camera> camera;  // from the calibration matching the image folder
  std::optional<DetectionSet> detections;
  bool has_groundtruth = false;
};

// Throws InputError naming the file on a missing gray.txt, missing images, bad calibration or a
// detections file that does not parse.
SequenceData readSequence(const std::filesystem::path& dir,
                          const SequenceReadOptions& options = {});

// Sequence folders (those holding a gray.txt) directly under a dataset folder, sorted by name.
std::vector<std::filesystem::path> listSequences(const std::filesystem::path& dataset_dir);

}  // namespace semloc
