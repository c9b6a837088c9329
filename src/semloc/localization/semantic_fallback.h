#pragma once

#include <vector>

#include "semloc/localization/landmark_index.h"
#include "semloc/localization/localization_result.h"
#include "semloc/localization/map_matching.h"

namespace semloc {

// semantic-fallback (beyond the paper). With fewer than fallback_inliers semantic inliers, or
// to verify a semantic pose (fallback_agreement > 0), the query's unlabelled keypoints (outside
// every box, so outside movable ones) are matched against every landmark of the same
// candidates, with the same early stop, and RANSAC runs on the union (the semantic
// correspondences first). The union's pose replaces the result's when the semantic one had
// too few inliers, or when the semantic pose explains less than fallback_agreement of the
// union pose's support among the union's correspondences (look-alike objects elsewhere). Then
// result.match_set becomes "semantic+unlabelled" and the additions join `matched`.
// `semantic` and `used`: the first match set's aggregated correspondences and their keys.
void semanticFallback(const MapMatchContext& ctx, const std::vector<LandmarkIndex>& all_landmarks,
                      const std::vector<Correspondence2D3D>& semantic, UsedKeys used,
                      std::vector<CandidateMatches>& matched, LocalizationResult& result);

}  // namespace semloc
