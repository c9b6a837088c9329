#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "semloc/features/extractor.h"
#include "semloc/synth/scene.h"

namespace semloc {

// Cross-instance look-alikeness of one static kind: the share of a front texture's SIFT features
// with a ratio-0.7 match in a second view (a tilted, rescaled, noisy warp) of the same instance,
// and in the same view of another instance of the kind.
struct LookAlike {
  int instances = 0;
  double same = 0;       // mean share, instance against its own second view
  double different = 0;  // mean share, instance against another instance's second view
  nlohmann::json toJson() const;
};

// For the static kinds handrail, vent, light and sign of `state` (at most `max_instances` each).
std::map<std::string, LookAlike> lookAlikeness(const SynthWorld& world, const SceneState& state,
                                               const FeatureExtractor& extractor,
                                               int max_instances = 6);

}  // namespace semloc
