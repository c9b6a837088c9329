#include "semloc/localization/semantic_prior.h"

#include "semloc/util/error.h"

namespace semloc {

std::string matchSemanticsName(MatchSemantics s) {
  switch (s) {
    case MatchSemantics::kStaticSameClass:
      return "static same class";
    case MatchSemantics::kUnlabelled:
      return "unlabelled";
    case MatchSemantics::kInconsistent:
      return "class-inconsistent";
    case MatchSemantics::kMovable:
      return "movable";
  }
  return "?";
}

double SemanticPriorOptions::weight(MatchSemantics s) const {
  switch (s) {
    case MatchSemantics::kStaticSameClass:
      return static_weight;
    case MatchSemantics::kUnlabelled:
      return unlabelled_weight;
    case MatchSemantics::kInconsistent:
      return inconsistent_weight;
    case MatchSemantics::kMovable:
      return movable_weight;
  }
  return unlabelled_weight;
}

void SemanticPriorOptions::Check() const {
  for (const double w : {static_weight, unlabelled_weight, inconsistent_weight, movable_weight})
    require(w > 0 && w <= 1, "semantic prior: every weight must be in (0, 1]");
  require(retrieval_movable_weight >= 0 && retrieval_movable_weight <= 1,
          "semantic prior: retrieval_movable_weight must be in [0, 1]");
  require(max_movable_share > 0 && max_movable_share <= 1,
          "semantic prior: max_movable_share must be in (0, 1]");
}

nlohmann::json SemanticPriorOptions::toJson() const {
  return {{"static_weight", static_weight},
          {"unlabelled_weight", unlabelled_weight},
          {"inconsistent_weight", inconsistent_weight},
          {"movable_weight", movable_weight},
          {"max_movable_share", max_movable_share},
          {"retrieval_movable_weight", retrieval_movable_weight}};
}

MatchSemantics matchSemantics(const LabelSet& query_labels, int landmark_class,
                              const ClassMasks& classes) {
  const bool landmark_static = landmark_class >= 0 && classes.statik.has(landmark_class);
  const bool landmark_movable = landmark_class >= 0 && classes.movable.has(landmark_class);
  if (landmark_static && query_labels.has(landmark_class)) return MatchSemantics::kStaticSameClass;
  if (landmark_movable || query_labels.intersects(classes.movable)) return MatchSemantics::kMovable;
  if (landmark_static && query_labels.intersects(classes.statik))
    return MatchSemantics::kInconsistent;
  return MatchSemantics::kUnlabelled;
}

MatchSemantics pairMatchSemantics(const LabelSet& labels0, const LabelSet& labels1,
                                  const ClassMasks& classes) {
  const LabelSet static0 = labels0 & classes.statik, static1 = labels1 & classes.statik;
  if (static0.intersects(static1)) return MatchSemantics::kStaticSameClass;
  if (labels0.intersects(classes.movable) || labels1.intersects(classes.movable))
    return MatchSemantics::kMovable;
  if (static0 && static1) return MatchSemantics::kInconsistent;
  return MatchSemantics::kUnlabelled;
}

}  // namespace semloc
