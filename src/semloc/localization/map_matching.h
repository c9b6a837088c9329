#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <unordered_set>
#include <vector>

#include "semloc/localization/landmark_index.h"
#include "semloc/localization/localizer_options.h"
#include "semloc/localization/query_features.h"
#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"

namespace semloc {

// A 2D-3D correspondence: query keypoint, landmark, and the map frame and keypoint it came
// through.
struct Correspondence2D3D {
  int query = -1, landmark = -1, frame = -1, map_keypoint = -1;
};

// The correspondences found through one retrieved map frame.
struct CandidateMatches {
  int frame = -1;
  int order = 0;  // retrieval rank
  std::vector<Correspondence2D3D> corrs;
};

// The map frames to match, in order: the frame and its retrieval rank.
struct Candidate {
  int frame = -1;
  int order = 0;
};

// Query keypoints with their descriptors (CV_32F for float features) and, for
// MatcherOptions::mutual, their own matcher.
struct QueryRows {
  std::vector<int> rows;  // query keypoint per row
  cv::Mat descriptors;
  std::unique_ptr<FrameMatcher> reverse;
};

// One set of query keypoints to match against the map, with what matching it needs.
struct QueryMatchSet {
  QueryRows all;            // every keypoint of the set (pooled matching only; empty per class)
  bool class_rule = false;  // keep a match only when landmarkClassConsistent
  // Per-class ratio test (LocalizerOptions::per_class_ratio, with the class rule): the set's
  // keypoints labelled with each class, in class id order (a keypoint in several classes'
  // boxes is in several).
  std::vector<int> class_ids;
  std::vector<QueryRows> per_class;
};
// per_class_classes: the classes (bit mask) to split the set by for matchToMapPerClass, which
// then is the set's only matcher (`all` is left empty); 0 = pooled matching (matchToMap).
QueryMatchSet makeQueryMatchSet(const QueryFeatures& query, const std::vector<int>& rows,
                                bool class_rule, const MatcherOptions& options,
                                const LabelSet& per_class_classes = {});

// Stage 2: the vocabulary tree's best frames for the query descriptors, keeping only those near
// the best-scored one (LocalizerOptions::neighbourhood_m / _deg), in retrieval order.
// weights: one per descriptor row for a weighted query (retrievalWeights), or empty.
std::vector<Candidate> retrieveCandidates(const SparseMap& map, const cv::Mat& descriptors,
                                          const std::vector<float>& weights,
                                          const LocalizerOptions& options);

// Everything matchToMap needs besides the set and the frame.
struct MapMatchContext {
  const SparseMap& map;
  const QueryFeatures& query;
  const LocalizerOptions& options;
  uint64_t seed = 0;        // the essential check's RANSAC seed
  ClassMasks classes = {};  // the map's static and movable classes (the semantic prior)
};

// Stage 3 for one candidate: the set's ratio-test matches to the frame's landmark keypoints,
// the class rule when the set asks for it, then (LocalizerOptions::essential_check) only the
// matches consistent with an essential matrix.
CandidateMatches matchToMap(const MapMatchContext& ctx, const QueryMatchSet& set,
                            const LandmarkIndex& index, const Candidate& candidate);

// Stage 3 with the paper's interclass matching: the set's keypoints of each class against the
// frame's landmarks of that class only, so that the ratio test's second neighbour is of the
// same class; a keypoint matched through several classes keeps its closest match. The
// essential check as in matchToMap.
CandidateMatches matchToMapPerClass(const MapMatchContext& ctx, const QueryMatchSet& set,
                                    const ClassLandmarkIndexes& index, const Candidate& candidate);

// A candidate's matching (matchToMap or matchToMapPerClass bound to its indexes).
using CandidateMatcher = std::function<CandidateMatches(const Candidate&)>;

// The matcher over candidates in order, stopping once the matches reach
// LocalizerOptions::early_break_landmarks distinct landmarks.
std::vector<CandidateMatches> matchCandidates(const MapMatchContext& ctx,
                                              const CandidateMatcher& match_one,
                                              const std::vector<Candidate>& candidates);

// Landmarks and query keypoints already used by aggregated correspondences.
struct UsedKeys {
  std::unordered_set<int> landmarks, queries;
};

// Candidates ranked by their correspondence count (ties: the given order); appends each
// correspondence whose landmark and query keypoint are both still unused to `out`.
void aggregateCorrespondences(std::vector<CandidateMatches> candidates,
                              std::vector<Correspondence2D3D>& out, UsedKeys& used);

}  // namespace semloc
