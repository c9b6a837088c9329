#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semloc/semantic/classes.h"

namespace semloc {

// One object detection: class, score, axis-aligned box [x0, y0, x1, y1] in pixels
// (continuous coordinates: the image spans [-0.5, width - 0.5]; boxes are clipped to
// [0, width] x [0, height] for simplicity of use with integer pixel masks).
struct Detection {
  int class_id = 0;
  float score = 1.0f;
  cv::Rect2f box;  // x, y, width, height
};

// Detections of one image sequence, keyed by image path as listed (relative to the sequence
// folder, e.g. "gray/1561133532.png", or the bare file name for a plain folder).
// File format (JSON):
//   {"classes": [{"name":"vent","id":1,"static":true}, ...],   (optional: default ISS set)
//    "meta": {...free-form provenance...},
//    "images": {"<key>": [{"class": "vent", "score": 0.9, "box": [x0,y0,x1,y1]}, ...]}}
struct DetectionSet {
  ClassSet classes = ClassSet::defaultIss();
  nlohmann::json meta = nlohmann::json::object();
  std::map<std::string, std::vector<Detection>> images;

  // Detections of an image by key; also tries its bare file name and stored keys with the same
  // file name ("1.png" finds "gray/1.png"). Empty when absent.
  const std::vector<Detection>& find(const std::string& key) const;
  bool contains(const std::string& key) const;
};

// Loads and validates a detections file: unknown class, NaN or non-finite numbers, empty boxes
// (x1 <= x0 or y1 <= y0) and scores outside [0, 1] are InputErrors naming the file, the image
// and the entry. `classes` overrides the file's own class list when given.
DetectionSet loadDetections(const std::filesystem::path& path, const ClassSet* classes = nullptr);
void saveDetections(const std::filesystem::path& path, const DetectionSet& detections);
nlohmann::json detectionsToJson(const DetectionSet& detections);

// Clips boxes to the image; a box wholly outside the image is an InputError naming the image key
// and the entry index.
std::vector<Detection> clipDetections(const std::vector<Detection>& detections, cv::Size size,
                                      const std::string& image_key);

// Reads a YOLO label file ("class_id cx cy w h" per line, normalised to [0, 1]).
std::vector<Detection> readYoloLabels(const std::filesystem::path& path, cv::Size size,
                                      const ClassSet& classes);

}  // namespace semloc
