#pragma once

#include <vector>

#include "semloc/localization/landmark_index.h"
#include "semloc/localization/localization_result.h"
#include "semloc/localization/map_matching.h"

namespace semloc {

// Stage 4 of semantic-weighted (beyond the paper, issue 14): every keypoint outside the first
// set (the static-labelled ones) is matched against every landmark of the first set's
// candidates, with the same early stop; no correspondence is dropped for its semantics. The
// union's pose comes from estimatePoseWeighted (ordered sampling and a score weighted by each
// correspondence's semantics); the additions join `matched`. Without detections the first set
// is empty and this is the baseline's matching and RANSAC.
// `first` and `used`: the first set's aggregated correspondences and their keys. Returns the
// union's correspondences.
std::vector<Correspondence2D3D> weightedUnion(const MapMatchContext& ctx,
                                              const std::vector<LandmarkIndex>& all_landmarks,
                                              const std::vector<Correspondence2D3D>& first,
                                              UsedKeys used, std::vector<CandidateMatches>& matched,
                                              LocalizationResult& result);

}  // namespace semloc
