#pragma once

#include <cstdint>
#include <vector>

#include "semloc/geometry/pose.h"
#include "semloc/map/map_sequence.h"
#include "semloc/map/map_stages.h"

namespace semloc {

// Stage 1a: the survey pose of every image, perturbed per axis (normal, seeded by `seed`) when
// a noise is > 0 (simulates a misregistered map).
std::vector<Rigid3> surveyPoses(const MapSequence& sequence, double noise_cm, double noise_deg,
                                uint64_t seed);

// Stage 1b: the keyframes. The first pose is one; a later one when it moved at least
// min_baseline_m or min_rotation_deg from the last keyframe (a threshold of 0 is unused; both 0:
// every pose).
Keyframes selectKeyframes(const std::vector<Rigid3>& T_world_cam, double min_baseline_m,
                          double min_rotation_deg);

}  // namespace semloc
