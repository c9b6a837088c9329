#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "semloc/detection/detector.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// An image to detect on: its file and the key it gets in the detections file.
struct DetectImage {
  std::string key;
  std::filesystem::path path;
};

// The images of `input`:
// - a dataset sequence folder (holding gray/): every image of gray/ and of gray_raw/ (when
//   present), keyed "gray/<name>" and "gray_raw/<name>", as semloc synth writes detections;
// - a plain folder: its image files (png, jpg, jpeg, bmp, tif, tiff, pgm, ppm), keyed by name;
// - a text file: one image path per line (relative to the file's folder; '#' comments), keyed
//   as listed.
// Sorted by key (folders). Throws InputError naming `input` when it holds no image.
std::vector<DetectImage> listDetectImages(const std::filesystem::path& input);

// Progress: (images done, total); called from one thread at a time.
using DetectProgress = std::function<void(size_t, size_t)>;

// Detections of images and the time they took.
struct DetectRun {
  DetectionSet detections;
  std::vector<double> ms;  // per image (reading + inference + decoding), in `images` order
  double wall_seconds = 0;
  double medianMs() const;
};

// Detects on every image with options.threads workers (each its own network); the boxes of an
// image do not depend on the thread count. The result's classes are the card's, its meta names
// the model, card and settings (no timings: the file is reproducible). An unreadable image is an
// InputError naming it; nothing is written here (saveDetections writes atomically).
DetectRun detectImages(const DetectorOptions& options, const std::vector<DetectImage>& images,
                       const DetectProgress& progress = {});

// The detections in another class set, by class name (a map's or a dataset's classes); boxes of
// classes `to` lacks are dropped, and so are the ids of classes it names differently.
DetectionSet toClassSet(const DetectionSet& detections, const ClassSet& to);

// Reads an image as 8-bit (gray or BGR, as stored); throws InputError naming the file when it
// cannot be decoded.
cv::Mat readDetectImage(const std::filesystem::path& path);

}  // namespace semloc
