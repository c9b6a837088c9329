#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/localization/query_features.h"

namespace semloc {

// What a 2D-3D correspondence's semantics say about it (semantic-weighted relocalization and
// the fallback's union, issue 14), from the most trusted to the least.
enum class MatchSemantics {
  kStaticSameClass,  // the query keypoint carries the landmark's static class
  kUnlabelled,       // the keypoint or the landmark has no class (a detector miss, bare wall)
  kInconsistent,     // both of static classes, but different ones
  kMovable,          // the keypoint lies in a movable-class box or the landmark is movable
};
std::string matchSemanticsName(MatchSemantics s);

// The prior of each kind: the weight of its correspondences in ordered sampling and in the
// score of a pose hypothesis (estimators/estimateAbsolutePoseWeighted).
struct SemanticPriorOptions {
  double static_weight = 1.0;
  double unlabelled_weight = 0.5;
  double inconsistent_weight = 0.1;
  double movable_weight = 0.1;
  // Movable objects as negative evidence: a hypothesis more than this share of whose inliers
  // are movable is rejected. 1 = off.
  double max_movable_share = 1.0;
  // Retrieval: the weight of the words of query keypoints in movable-class boxes (the others
  // weigh 1).
  double retrieval_movable_weight = 0.1;

  double weight(MatchSemantics s) const;
  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
};

MatchSemantics matchSemantics(const LabelSet& query_labels, int landmark_class,
                              const ClassMasks& classes);

// The same for a 2D-2D match between the keypoints of two images (the relative-pose
// experiment's `weighted` mode): static same class when both carry a common static class, then
// movable when either lies in a movable box, class-inconsistent when both are static but share
// no class, else unlabelled.
MatchSemantics pairMatchSemantics(const LabelSet& labels0, const LabelSet& labels1,
                                  const ClassMasks& classes);

}  // namespace semloc
