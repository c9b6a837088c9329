#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "semloc/estimators/absolute_pose.h"
#include "semloc/localization/localization_mode.h"
#include "semloc/localization/semantic_prior.h"
#include "semloc/matching/matcher.h"

namespace semloc {

struct LocalizerOptions {
  LocalizationMode mode = LocalizationMode::kSemantic;
  int candidates = 20;  // vocabulary-tree candidates matched (ranked by landmark matches)
  // 2D-3D matching (matching/FrameMatcher): ratio test, mutual check, FLANN. The map stores no
  // Laplacian signs, so laplacian_sign must stay off here (Check() says so).
  MatcherOptions matcher{.ratio = 0.7, .laplacian_sign = false};
  // Semantic modes: the paper's interclass matching, the ratio test within each class (the
  // second-nearest neighbour is a landmark of the same class); false = one ratio test against
  // every static landmark, then the class rule (semloc before issue 13).
  bool per_class_ratio = true;
  // exclude-movable and semantic-fallback's additions match against landmarks of no movable
  // class (unlabelled and static ones); true = every landmark (semloc before issue 13 item 4).
  bool movable_landmarks = false;
  int early_break_landmarks = 100;  // stop matching candidates after this many landmarks (0 = off)
  // Candidates must lie near the best-scored one (camera centres within this many metres and
  // optical axes within this many degrees): a query is in one place, and far candidates only
  // bring matches of look-alike objects elsewhere (the module's mirrored walls). 0 = off
  // (Astrobee: every candidate).
  double neighbourhood_m = 1.0;
  double neighbourhood_deg = 40;
  bool essential_check = false;   // per candidate: keep only matches consistent with an E
  double essential_px = 2.0;      // its inlier bound (pixels)
  int essential_min_inliers = 8;  // candidates with fewer E inliers are dropped
  AbsolutePoseOptions ransac;     // 3 px, 1000 iterations, Cauchy refinement
  int min_inliers = 10;           // success bound
  // semantic-fallback: the semantic-weighted pose stands at this many inliers; below, the
  // baseline's attempt runs too and the pose with more inliers is taken.
  int fallback_inliers = 20;
  // The weighted modes: the weight of each kind of correspondence, negative evidence, and the
  // weight of movable keypoints' words in retrieval.
  SemanticPriorOptions prior;
  uint64_t seed = 0;             // per-query RANSAC seed (the batch runner mixes in the frame)
  bool force_extractor = false;  // allow extractor settings other than the map's
  // A learned extractor's model file for the query features ("" = the model search,
  // features/model_path.h); the map's extractor settings are kept otherwise.
  std::string model = "";
  // Fill LocalizationResult's picture fields (query keypoints, best map frame, its 2D-2D
  // correspondences). Off by default: the hot path is unchanged.
  bool keep_matches = false;

  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
};

}  // namespace semloc
