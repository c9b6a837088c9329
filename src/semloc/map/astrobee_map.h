#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "semloc/camera/camera.h"
#include "semloc/io/astrobee_map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"

namespace semloc {

// Astrobee's sparse maps <-> semloc maps (the file format: io/astrobee_map_file.h).
//
// Conventions: an Astrobee feature is stored undistorted and centred, (fx X / Z, fy Y / Z); a
// semloc keypoint is a pixel of the map's camera (distorted when the camera has distortion,
// OpenCV's pixel convention, as Astrobee's optical offset). Astrobee poses are world-to-camera,
// semloc's camera-to-world. Astrobee cameras: no distortion -> pinhole, [w] -> fov (the same
// Devernay-Faugeras model), [k1 k2 p1 p2 (k3)] -> radtan.

// Pixel of `camera` <-> Astrobee's undistorted centred coordinates.
Eigen::Vector2d pixelToAstrobee(const Camera& camera, const Eigen::Vector2d& pixel);
Eigen::Vector2d astrobeeToPixel(const Camera& camera, const Eigen::Vector2d& centred);

// The camera of an Astrobee map (its distorted image size); throws InputError naming `source`
// when it is not a valid semloc camera.
Camera cameraFromAstrobee(const AstrobeeCamera& camera, const std::string& source);
// The Astrobee camera of a semloc one; the undistorted image size is the distorted one (semloc
// does not keep one; it only sizes Astrobee's rectified images).
AstrobeeCamera cameraToAstrobee(const Camera& camera);

// The extractor name semloc records for an Astrobee detector it cannot reproduce
// ("astrobee-orgbrisk"); SURF maps get ExtractorOptions::surfDynamic() (Astrobee's settings).
std::string astrobeeExtractorName(const std::string& detector);
// The Astrobee detector of a map whose features semloc cannot reproduce (imported from
// Astrobee: ORGBRISK, TEBLID...), "" otherwise.
std::string foreignAstrobeeDetector(const SparseMap& map);
// Throws InputError naming `source` and the detector when the map's features are an Astrobee
// detector semloc cannot reproduce (localizing against it would match unlike descriptors).
void requireReproducibleFeatures(const SparseMap& map, const std::string& source);

// The histogram equalization of the Astrobee map a map was imported from (0 off, 1
// equalizeHist, 2 unknown, 3 CLAHE: Astrobee extracts its features after it), -1 when the map
// was not imported from Astrobee. semloc extracts query features from the images as they are.
int astrobeeHistogramEqualization(const SparseMap& map);

struct AstrobeeImportOptions {
  VocabularyOptions vocabulary;  // semloc's vocabulary, trained on the imported descriptors

  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
};

struct AstrobeeImportStats {
  size_t frames = 0, features = 0, landmarks = 0, observations = 0;
  // Matches dropped: a feature already observing an earlier landmark (semloc keeps the first);
  // landmarks left without any observation are dropped.
  size_t dropped_matches = 0, dropped_landmarks = 0;
  double median_reprojection_px = 0;  // of the observations, in the map's pixels
  std::string vocabulary;             // what became of Astrobee's vocabulary
  nlohmann::json toJson() const;
};

struct AstrobeeImportResult {
  SparseMap map;
  AstrobeeImportStats stats;
};

// A semloc map from an Astrobee map: its camera, every frame (name, or "frame<index>" when it
// has none; timestamp from a numeric file stem: integer as is, decimal as seconds; pose), every
// feature as a keypoint (size = scale, angle = orientation when stored, else 0 and -1) with its
// descriptor (CV_32F rows for SURF's float descriptors, CV_8U for binary ones), every landmark
// with its matches as observations. No labels (`semloc map label` adds them). Astrobee's DBoW2
// vocabulary is not semloc's format and is dropped; semloc's is trained on the descriptors. A
// SURF map takes semloc's SURF extractor (Astrobee's settings); any other detector is recorded
// by name (astrobeeExtractorName) and the map cannot localize. Throws InputError naming
// `source` (no pose, a rotation that is not one, a descriptor depth that is neither CV_32F nor
// CV_8U, a frame of no feature with others of some).
AstrobeeImportResult mapFromAstrobee(const AstrobeeMap& astrobee,
                                     const AstrobeeImportOptions& options,
                                     const std::string& source);

// The Astrobee map of a semloc map: camera, frames (names, poses world-to-camera, features
// undistorted and centred with their descriptors, scale and orientation when the keypoint has
// them), landmarks and their observations. Dropped: labels, classes, landmark classes and vote
// shares, timestamps, semloc's vocabulary and database (Astrobee has no place for them); no
// vocabulary is written (vocab_db absent). A map imported from Astrobee gets its detector name,
// histogram equalization, undistorted image size, orgbrisk threshold and descriptor name back;
// a semloc SURF map (oriented; 64-D as Astrobee's own, or 128-D) is written as detector SURF
// with histogram equalization 0.
// Throws InputError naming `source` for any other extractor (Astrobee cannot extract it).
AstrobeeMap mapToAstrobee(const SparseMap& map, const std::string& source);

}  // namespace semloc
