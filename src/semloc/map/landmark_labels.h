#pragma once

#include <vector>

#include "semloc/map/sparse_map.h"

namespace semloc {

// A landmark's class by majority vote of its observations.
struct ClassVote {
  int class_id = -1;     // -1: none
  float vote_share = 0;  // fraction of the observations voting for class_id
};

// The paper's map "augmented with semantic labels": every class of every observation's label
// set (frames[o.frame].labels[o.keypoint]) gets one vote, an unlabelled observation votes for
// none (-1). The most votes win; on a tie the smallest class id, and a class wins over none.
ClassVote voteLandmarkClass(const std::vector<Observation>& observations,
                            const std::vector<MapFrame>& frames);

// Stage 9b: sets every landmark's class_id and vote_share (voteLandmarkClass).
void labelLandmarks(const std::vector<MapFrame>& frames, std::vector<Landmark>& landmarks);

// Stage 9c: links each observed keypoint to its landmark (frames[f].landmark[k] = index).
void linkLandmarks(std::vector<MapFrame>& frames, const std::vector<Landmark>& landmarks);

}  // namespace semloc
