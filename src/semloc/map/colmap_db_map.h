#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "semloc/io/colmap_database.h"
#include "semloc/io/colmap_model.h"
#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// `semloc map from-colmap MODEL --database DB`: the map's keypoints and descriptors are the
// database's (COLMAP's own SIFT), not re-extracted, and each model point's track gives its
// landmark's observations directly (COLMAP's point2D index is the keypoint's row in the
// database). The descriptors are converted to OpenCV's SIFT convention
// (siftDescriptorsFromColmap), and the map's extractor is semloc's "sift" (OpenCV's SIFT with
// its defaults): such a map localizes queries with OpenCV's SIFT matched against COLMAP's
// descriptors (the same descriptor; the detectors differ in details, so fewer matches than a
// map made by one extractor). No images are read.
struct ColmapDatabaseImportOptions {
  ColmapSiftNormalization normalization = ColmapSiftNormalization::kL1Root;  // COLMAP's default
  // The database's keypoints must lie within this distance of the model's 2D points (both are
  // COLMAP's: they differ only when the database belongs to another model).
  double max_mismatch_px = 0.01;
  VocabularyOptions vocabulary;

  void Check() const;  // throws OptionError
};

struct ColmapDatabaseImportStats {
  size_t images = 0, keypoints = 0, model_points = 0, landmarks = 0, observations = 0;
  size_t dropped_points = 0;  // points with fewer than two observations
  nlohmann::json toJson() const;
};

struct ColmapDatabaseImportResult {
  SparseMap map;
  ColmapDatabaseImportStats stats;
};

// Throws InputError naming `database_path` (an image of the model missing from the database,
// without descriptors, descriptors not 128-d, keypoint counts or positions other than the
// model's 2D points) or the model (camera).
ColmapDatabaseImportResult mapFromColmapDatabase(
    const ColmapModel& model, const std::filesystem::path& database_path,
    const ColmapDatabaseImportOptions& options,
    const std::optional<DetectionSet>& detections = std::nullopt);

// The way back (`map export-colmap MAP OUT --database DB`): a COLMAP database for
// mapToColmap(map): every keypoint (as the model's 2D points), the descriptors when the map's
// extractor is semloc's sift (converted with siftDescriptorsToColmap; other descriptors have no
// place in COLMAP's 128-byte rows and are left out), and for each pair of frames the matches of
// each landmark's observations with its next three (a track of up to four observations is
// complete; longer ones are linked through COLMAP's transitivity) as verified two-view inliers
// (COLMAP's point_triangulator re-triangulates them from the poses). Returns the number of
// image pairs.
size_t writeMapColmapDatabase(const SparseMap& map, const ColmapModel& model,
                              const std::filesystem::path& path,
                              ColmapSiftNormalization normalization);

}  // namespace semloc
