#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace semloc {

struct ContactSheetOptions {
  std::vector<std::string> sequences;  // empty = every sequence of the dataset
  int frames_per_sequence = 1;         // evenly spaced (the map gets two more)
  int tile_width = 240;                // each frame is scaled to this width
  int columns = 4;
  std::string detections_file = "detections_gt.json";  // boxes drawn on the frames
  void Check() const;
};

// A grid of `gray/` frames of a dataset (map and query sequences) with their boxes and class
// names drawn, each tile captioned with its sequence (8-bit BGR).
cv::Mat makeContactSheet(const std::filesystem::path& dataset_dir,
                         const ContactSheetOptions& options = {});

}  // namespace semloc
