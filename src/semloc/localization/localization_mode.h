#pragma once

#include <string>
#include <vector>

namespace semloc {

// Named configurations of the relocalizer (one code path, see docs/ARCHITECTURE.md).
enum class LocalizationMode {
  kBaseline,          // no semantics
  kSemantic,          // the paper: static-class boxes only, class-consistent 2D-3D matches
  kSemanticFallback,  // semantic-weighted; when too few inliers, the baseline's attempt too
  kExcludeMovable,    // everything except keypoints inside movable-class boxes
  kSemanticWeighted,  // beyond the paper: no match discarded, each weighted by its semantics
};
std::string localizationModeName(LocalizationMode mode);
LocalizationMode localizationModeFromName(const std::string& name);  // throws OptionError
// Every mode's name, in enum order (the order of tables and help texts).
const std::vector<std::string>& localizationModeNames();

// What a mode does at each stage of Localizer::localize, decided once per localizer: the
// stages read these fields instead of testing the mode.
struct ModeStrategy {
  // Where query features are detected.
  enum class Mask {
    kWholeImage,      // baseline
    kStaticBoxes,     // semantic: inside static-class boxes
    kOutsideMovable,  // exclude-movable: everywhere but movable-class boxes
  } mask = Mask::kWholeImage;
  // Which query keypoints make the first match set (the others may be kept for the fallback).
  enum class Primary {
    kAll,             // every keypoint
    kNotMovable,      // keypoints with no movable label
    kStaticLabelled,  // keypoints with a static label; unlabelled ones kept as additions
    kStaticFirst,     // keypoints with a static label; every other one kept as an addition
  } primary = Primary::kAll;
  // The first match set is matched against static-class landmarks only, and a 2D-3D match is
  // kept only when the query keypoint carries the landmark's class (landmarkClassConsistent).
  bool static_landmarks = false;
  // semantic-fallback: when the first attempt has fewer than fallback_inliers inliers, the
  // baseline's strategy runs on the same features, and the pose with more inliers is taken.
  bool fallback = false;
  // The landmarks that are not matched by class (exclude-movable's) leave out landmarks of
  // movable classes: a moved bag the query's detector misses must not match its old place
  // (LocalizerOptions::movable_landmarks turns this off).
  bool non_movable_landmarks = false;
  // semantic-weighted: the first set's and the additions' correspondences always make one set,
  // and its pose comes from RANSAC weighted by each correspondence's semantics
  // (LocalizerOptions::prior, estimatePoseWeighted).
  bool weighted = false;
  // Retrieval weighs the words of query keypoints in movable-class boxes down (they describe
  // objects that may have moved since the survey): retrievalWeights.
  bool retrieve_weighted = false;
  std::string match_set = "all";  // LocalizationResult::match_set of the first match set

  bool needsAllLandmarks() const { return !static_landmarks || fallback || weighted; }
  bool needsStaticLandmarks() const { return static_landmarks; }
};
ModeStrategy modeStrategy(LocalizationMode mode);

}  // namespace semloc
