#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "semloc/features/extractor.h"
#include "semloc/io/colmap_model.h"
#include "semloc/map/build_run.h"
#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// A semloc map as a COLMAP model: camera 1 (cameraToColmap), image i + 1 per frame i (its pose
// world-to-camera, every keypoint as a 2D point, linked to its landmark), point l + 1 per landmark
// l (mean reprojection error, track = observations, grey colour: the map holds no colours).
// Descriptors, labels, classes and the vocabulary have no place in the model and are dropped.
ColmapModel mapToColmap(const SparseMap& map);

struct ColmapImportOptions {
  ExtractorOptions extractor = ExtractorOptions::surfDynamic();  // the map's features
  // A model point is associated in an image with the nearest new keypoint within this distance
  // of its reprojection (pixels), each keypoint with one point at most (the nearest).
  double max_distance_px = 3.0;
  VocabularyOptions vocabulary;
  int threads = 0;  // feature extraction; 0 = all cores (the map does not depend on it)

  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
};

struct ColmapImportStats {
  size_t images = 0, model_points = 0, model_observations = 0;
  size_t keypoints = 0, associated = 0;      // observations matched to a new keypoint
  size_t landmarks = 0, dropped_points = 0;  // points left with fewer than two observations
  double median_distance_px = 0;             // of the associations
  nlohmann::json toJson() const;
};

struct ColmapImportResult {
  SparseMap map;
  ColmapImportStats stats;
};

// A semloc map from a COLMAP model and its images (`images_dir` / each image's name): the
// model's camera (one camera: several with different parameters are refused) and poses, features
// re-extracted with semloc's extractor and labelled from `detections` when given, each model
// point a landmark at its position observed by the keypoints associated with it in each image of
// its track (see max_distance_px); points with fewer than two observations are dropped. A
// vocabulary is trained on the descriptors. Frame names are the model's image names, timestamps
// their numeric file stems (else the image id). Throws InputError naming the image or camera
// (missing image, unsupported camera model, image size not the camera's).
ColmapImportResult mapFromColmap(const ColmapModel& model, const std::filesystem::path& images_dir,
                                 const ColmapImportOptions& options,
                                 const std::optional<DetectionSet>& detections = std::nullopt,
                                 const BuildProgress& progress = {});

// The model's one camera (several cameras are accepted when their parameters are equal); throws
// InputError naming `source` otherwise or for an unsupported camera model.
Camera colmapModelCamera(const ColmapModel& model, const std::string& source);
// A frame's timestamp: the image name's numeric file stem, else the image id.
int64_t colmapImageTimestamp(const std::string& name, uint32_t id);

}  // namespace semloc
