#pragma once

#include <optional>
#include <string>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/estimators/relative_pose.h"
#include "semloc/evaluation/two_view_metrics.h"
#include "semloc/features/extractor.h"
#include "semloc/localization/semantic_prior.h"
#include "semloc/matching/matcher.h"
#include "semloc/pipeline/class_passes.h"
#include "semloc/semantic/classes.h"
#include "semloc/semantic/detections.h"
#include "semloc/semantic/labels.h"

namespace semloc {

// The paper's image-matching experiment, for one pair of images.
//   baseline: no semantics.
//   pre:  features detected only inside boxes (one pass per class by default), matched only
//         between keypoints of the same class (ratio test within the class), pooled.
//   post: match everything (ratio test over all features), keep class-consistent matches.
//   weighted: match everything, discard nothing; each match weighs its semantics
//         (pairMatchSemantics, SemanticPriorOptions) in a five-point RANSAC with ordered
//         sampling and a weighted score (estimateRelativePoseWeighted; beyond the paper, issue 14).
enum class TwoViewMode { kBaseline, kPre, kPost, kWeighted };
std::string twoViewModeName(TwoViewMode mode);
TwoViewMode twoViewModeFromName(const std::string& name);  // throws OptionError
const std::vector<std::string>& twoViewModeNames();        // in TwoViewMode order

struct TwoViewOptions {
  TwoViewMode mode = TwoViewMode::kBaseline;
  // pre/post: only long-term static classes, the paper's filter ("matches within long-term
  // static objects"); false = every detected class, movable ones included (--all-classes).
  bool static_only = true;
  // pre: one detection pass per class, its budget proportional to its mask's area (the paper's
  // class-by-class masking); per-class-fixed: pre_pass_budget features per pass; union: one
  // pass in the union of the boxes.
  PrePasses pre_passes = PrePasses::kPerClassArea;
  int pre_pass_budget = 1024;
  ExtractorOptions extractor;
  MatcherOptions matcher;
  RelativePoseOptions pose;
  SemanticPriorOptions prior;  // weighted: the weight of each kind of match
  CorrectMatchOptions correct;
  double accurate_rotation_deg = 5.0;  // "accurate": rotation error below this ...
  double accurate_heading_deg = 30.0;  // ... and heading error below this

  void Check() const;
};

struct TwoViewImage {
  cv::Mat gray;                       // 8-bit grayscale
  std::vector<Detection> detections;  // clipped to the image
  Camera camera;
  // The features of `gray` over the whole image with the options' extractor, when the caller
  // already has them (a map frame's, a retrieval query's): baseline and post use them instead of
  // extracting again (pre detects inside the mask, so it always extracts). Not owned.
  const Features* unmasked = nullptr;
  // pre's features of `gray` inside the union of its classes' boxes (preUnionMask), when the
  // caller already has them: a learned extractor that selects keypoints after its network
  // (preSharesNetworkPass) gets them from the whole image's forward pass. Not owned.
  const Features* masked = nullptr;
};

// True when `pre` with this extractor detects inside the union of the class boxes and its
// features come from the same network pass as the whole image's (a learned extractor without
// masked_input), so that a caller can extract both at once (FeatureExtractor::extractEach).
bool preSharesNetworkPass(const ExtractorOptions& extractor);
// The mask `pre` detects inside on that path: the union of the boxes of the classes it uses.
cv::Mat preUnionMask(const TwoViewImage& img, const ClassSet& classes,
                     const TwoViewOptions& options);

// Work that the modes of one pair share: the matches of the two images' whole-image features,
// which baseline, post and weighted all start from. Filled by the first of them to run and
// reused by the others; valid only for calls with the same two images and the same options but
// the mode. A mode that reuses them reports the milliseconds they took (its own cost alone).
struct TwoViewPairCache {
  std::optional<std::vector<cv::DMatch>> whole_matches;
  double ms_whole_matches = 0;
};

struct TwoViewResult {
  Features features0, features1;
  std::vector<LabelSet> labels0, labels1;
  std::vector<cv::DMatch> matches;      // queryIdx -> features0, trainIdx -> features1
  std::vector<Eigen::Vector2d> x0, x1;  // normalised undistorted coordinates of the matches
  std::vector<double> weights;          // weighted: each match's prior (else empty)
  RelativePoseResult pose;
  double ms_features = 0, ms_matching = 0, ms_pose = 0;
};

// Masks, features, labels, matching and the five-point relative pose for one pair.
// cache (optional): shared with the pair's other modes (TwoViewPairCache).
TwoViewResult runTwoView(const TwoViewImage& a, const TwoViewImage& b, const ClassSet& classes,
                         const TwoViewOptions& options, TwoViewPairCache* cache = nullptr);

// Keypoints and matches made by another tool (hloc's SuperPoint+SuperGlue, say) for one pair:
// keypoints in pixels of the images as given (OpenCV's convention, (0, 0) the centre of the
// top-left pixel), matches with queryIdx -> keypoints0 and trainIdx -> keypoints1.
struct ExternalMatches {
  std::vector<cv::KeyPoint> keypoints0, keypoints1;
  std::vector<cv::DMatch> matches;
};

// The pair's pose from external matches: baseline keeps them all, post keeps the
// class-consistent ones, weighted weighs them all (each keypoint labelled from its image's
// detections, as runTwoView labels its own features); pre, which detects inside the boxes, needs
// semloc's own features and throws OptionError. No extraction or matching is done (ms_features,
// ms_matching: 0).
TwoViewResult runTwoViewExternal(const TwoViewImage& a, const TwoViewImage& b,
                                 const ExternalMatches& external, const ClassSet& classes,
                                 const TwoViewOptions& options);

// Errors of a result against the true relative pose T_c1_c0 (camera a -> camera b).
struct TwoViewEvaluation {
  bool estimated = false;
  bool accurate = false;
  bool rotation_only = false;
  double rotation_deg = 0, heading_deg = 0;  // valid when estimated
  int num_correct = 0;
  double correct_ratio = 0;  // over all matches; 0 when there are none
};
TwoViewEvaluation evaluateTwoView(const TwoViewResult& result, const Camera& camera_b,
                                  const Rigid3& T_c1_c0, const TwoViewOptions& options);

}  // namespace semloc
