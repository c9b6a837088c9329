#pragma once

#include <vector>

#include "semloc/localization/localization_result.h"
#include "semloc/localization/map_matching.h"

namespace semloc {

// LocalizerOptions::keep_matches: picks the matched candidate with the most correspondences
// consistent with the result's pose (ties: more correspondences, then the earlier candidate)
// and stores all its matches, each marked inlier or not, in query keypoint order
// (result.best_frame, result.frame_matches).
void pictureMatches(const MapMatchContext& ctx, const std::vector<CandidateMatches>& matched,
                    LocalizationResult& result);

}  // namespace semloc
