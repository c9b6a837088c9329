#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "semloc/map/sparse_map.h"

namespace semloc {

// The semantic map from a full one: keeps keypoints with a label in `class_mask` and landmarks
// whose class is in it (observations restricted to kept keypoints; landmarks left with fewer
// than two observations dropped), remaps indices and rebuilds the retrieval database.
// The frame with only the keypoints `rows` (increasing), each with its descriptor, labels and
// landmark index as they were; name, time and pose kept.
MapFrame frameSubset(const MapFrame& frame, const std::vector<int>& rows);

SparseMap pruneMap(const SparseMap& map, const LabelSet& class_mask, const std::string& keep_name);

// Text summary: frames, landmarks, observations, per-class counts, bytes per section.
nlohmann::json mapInfo(const SparseMap& map);
std::string mapInfoText(const SparseMap& map);

}  // namespace semloc
