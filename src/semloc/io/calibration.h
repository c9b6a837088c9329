#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "semloc/camera/camera.h"

namespace semloc {

// Finds the calibration that describes the images in `image_dir`, as the Astrobee dataset lays
// it out: `gray_raw/` images are described by `distorted_calib.txt`, `gray/` (and any other
// folder) by `undistorted_calib.txt`; both files are looked for in the folder and its parent.
// Returns the path, or nothing.
std::optional<std::filesystem::path> findCalibration(const std::filesystem::path& image_dir);

// Loads a camera: `camera_file` (semloc JSON/YAML, or an Astrobee .txt calibration) when given,
// otherwise the calibration found next to the images. `image_size` gives the size for .txt
// calibrations. Returns nothing when no calibration exists.
std::optional<Camera> resolveCamera(const std::optional<std::filesystem::path>& camera_file,
                                    const std::filesystem::path& image_dir, cv::Size image_size);

// A stand-in camera for images with no calibration: the Astrobee nav_cam's focal length scaled
// to the image width, principal point at the centre, no distortion.
Camera assumedCamera(cv::Size image_size);

}  // namespace semloc
