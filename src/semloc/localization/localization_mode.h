#pragma once

#include <string>
#include <vector>

namespace semloc {

// Named configurations of the relocalizer (one code path, see docs/ARCHITECTURE.md).
enum class LocalizationMode {
  kBaseline,          // no semantics
  kSemantic,          // the paper: static-class boxes only, class-consistent 2D-3D matches
  kSemanticFallback,  // semantic; when too few inliers, add unlabelled keypoints outside movables
  kExcludeMovable,    // everything except keypoints inside movable-class boxes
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
    kWholeImage,       // baseline
    kStaticBoxes,      // semantic: inside static-class boxes
    kOutsideMovable,   // exclude-movable: everywhere but movable-class boxes
    kStaticOrUnboxed,  // semantic-fallback: static boxes, and outside movable boxes
  } mask = Mask::kWholeImage;
  // Which query keypoints make the first match set (the others may be kept for the fallback).
  enum class Primary {
    kAll,             // every keypoint
    kNotMovable,      // keypoints with no movable label
    kStaticLabelled,  // keypoints with a static label; unlabelled ones kept as additions
  } primary = Primary::kAll;
  // The first match set is matched against static-class landmarks only, and a 2D-3D match is
  // kept only when the query keypoint carries the landmark's class (landmarkClassConsistent).
  bool static_landmarks = false;
  // semantic-fallback: unlabelled keypoints are matched against every landmark and the union
  // replaces the first pose when it has too few inliers or disagrees with it.
  bool fallback = false;
  // The landmarks that are not matched by class (exclude-movable's, the fallback's additions)
  // leave out landmarks of movable classes: a moved bag the query's detector misses must not
  // match its old place (LocalizerOptions::movable_landmarks turns this off).
  bool non_movable_landmarks = false;
  std::string match_set = "all";  // LocalizationResult::match_set of the first match set

  bool needsAllLandmarks() const { return !static_landmarks || fallback; }
  bool needsStaticLandmarks() const { return static_landmarks; }
};
ModeStrategy modeStrategy(LocalizationMode mode);

}  // namespace semloc
