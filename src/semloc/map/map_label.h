#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "semloc/map/sparse_map.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// What labelMap changed.
struct MapLabelStats {
  size_t frames = 0;                  // frames of the map
  size_t frames_with_detections = 0;  // frames found in the detections file
  size_t keypoints = 0, labelled_keypoints = 0;
  size_t landmarks = 0, labelled_landmarks = 0;  // landmarks with a class after the vote
  nlohmann::json toJson() const;
};

// The paper's map "augmented with semantic labels" for a map that has none (or other ones): the
// map takes the detections' class set, every keypoint of every frame gets the classes of the
// boxes containing it (labelKeypoints on the frame's detections, found by frame name as
// DetectionSet::find does; a frame without detections gets no labels) and every landmark the
// majority class of its observations (labelLandmarks, as buildMap does). Features, landmarks and
// poses are unchanged. Throws InputError naming `source` when a box lies wholly outside its
// image or the detections' classes have ids the map cannot hold.
MapLabelStats labelMap(SparseMap& map, const DetectionSet& detections, const std::string& source);

}  // namespace semloc
