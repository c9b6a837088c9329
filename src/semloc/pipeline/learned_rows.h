#pragma once

#include <string>

#include "semloc/pipeline/relpose_experiment.h"
#include "semloc/report/table.h"

namespace semloc {

// Said wherever the learned rows appear.
inline constexpr const char* kLearnedRowsNote =
    "XFeat rows: learned features (XFeat, top-4096, ONNX in OpenCV dnn) with a simple "
    "mutual-nearest-neighbour matcher, not a learned matcher that reasons about geometry such "
    "as SuperGlue; same query-map pairs as the SURF rows (the SURF map's retrieval), static "
    "classes for pre/post.";

// The paper's learned column beside the classical one, over every pair ("all"): one row per
// extractor and mode ("surf baseline", ..., "xfeat post"), columns mean heading and rotation
// error (deg, pairs with a baseline), mean correct-match ratio, success (estimated) rate,
// accurate rate, matches per pair and milliseconds per pair for matching and pose.
Table learnedComparisonTable(const RelposeExperiment& classical, const RelposeExperiment& learned);

// The extractor name of an experiment's two-view rows (pair_extractor, else the map's).
std::string pairExtractorName(const RelposeExperiment& experiment);

}  // namespace semloc
