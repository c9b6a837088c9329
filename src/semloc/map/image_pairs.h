#pragma once

#include <vector>

#include "semloc/map/build_run.h"
#include "semloc/map/map_stages.h"
#include "semloc/matching/matcher.h"
#include "semloc/retrieval/vocab_tree.h"

namespace semloc {

// Stage 3: the map's vocabulary: `given` (checked against the descriptor type) or one trained
// on the frames' descriptors. Throws InputError when the given one's type does not match.
VocabularyTree trainVocabulary(const std::vector<MapFrame>& frames, bool binary,
                               const VocabularyOptions& options, const VocabularyTree* given);

// Stage 4: the pairs to match: each frame with its next `temporal_neighbours` frames, plus its
// top `retrieval_candidates` frames in the retrieval database (one BoW vector per frame).
ImagePairs selectPairs(const RetrievalDatabase& database, size_t frames, int temporal_neighbours,
                       int retrieval_candidates);

struct PairMatchOptions {
  MatcherOptions matcher;
  std::string extractor_name;  // with SURF, Laplacian signs restrict candidates (same sign)
  int descriptor_norm = cv::NORM_L2;
  double focal = 1;                    // pixels
  double epipolar_threshold_px = 2.0;  // symmetric epipolar distance (each image), pixels
};

// Stage 5: matches of every pair (descriptor kNN with ratio test, in parallel), kept when their
// symmetric epipolar distance under the known poses (T_world_cam per frame) is within the
// threshold. One result per pair, in the order of `pairs`. `normalized`: the keypoints of each
// frame in normalized image coordinates.
std::vector<PairMatches> matchAndVerify(const std::vector<MapFrame>& frames,
                                        const std::vector<std::vector<Eigen::Vector2d>>& normalized,
                                        const std::vector<Rigid3>& T_world_cam,
                                        const ImagePairs& pairs, const PairMatchOptions& options,
                                        const BuildRun& run);

}  // namespace semloc
