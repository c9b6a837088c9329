#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>

#include "semloc/geometry/pose.h"
#include "semloc/synth/scene.h"

namespace semloc {

// Camera pose T_world_cam looking from `position` at `target`, image "up" towards `up`, then
// rolled by `roll_rad` about the optical axis.
Rigid3 lookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target,
              const Eigen::Vector3d& up, double roll_rad = 0.0);

// The camera path of one sequence: pose as a function of a continuous frame index (so that motion
// blur can sample inside the exposure), the frame count, and the wall spot the sequence looks at
// most (where a query session's changes are placed).
struct SequencePath {
  std::string name;
  int frames = 0;
  std::function<Rigid3(double frame)> pose;
  int focus_wall = 0;
  Eigen::Vector2d focus_uv = Eigen::Vector2d::Zero();  // wall coordinates (m)
};

// The year-0 mapping survey: passes along each long wall (at ~1.2 m), a forward and a backward
// pass down the module.
SequencePath mapSurveyPath(const SynthWorld& world, int frames, uint64_t seed);

// A query sequence by name (see synthSequenceNames()); throws OptionError for an unknown name.
SequencePath querySequencePath(const SynthWorld& world, const std::string& name, int frames,
                               uint64_t seed);

}  // namespace semloc
