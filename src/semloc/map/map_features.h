#pragma once

#include "semloc/map/build_run.h"
#include "semloc/map/map_sequence.h"
#include "semloc/map/map_stages.h"
#include "semloc/semantic/classes.h"

namespace semloc {

struct ExtractorOptions;

// Stage 2: features and labels of each keyframe, in parallel. With keep_static (the paper's
// semantic map) features are detected only inside boxes of a static class of `classes`
// (masking before detection, so a dynamic threshold spends its budget there). Each keypoint's
// label set holds the classes of the boxes containing it (none without detections); frames
// carry their name, time and keyframe pose, and no landmarks yet. Throws InputError when an
// image's size differs from the camera's.
MapFeatures extractFeatures(const MapSequence& sequence, const Keyframes& keyframes,
                            const ExtractorOptions& extractor, bool keep_static,
                            const ClassSet& classes, const BuildRun& run);

}  // namespace semloc
