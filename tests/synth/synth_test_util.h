#pragma once

#include <string>
#include <utility>
#include <vector>

#include "semloc/synth/generator.h"
#include "support/test_paths.h"

namespace semloc::test {

// Small, fast synthetic datasets for tests (640x480, few frames).
inline SynthOptions smallSynthOptions(std::vector<std::string> sequences = {"td_yaw"},
                                      int frames = 3, int map_frames = 6) {
  SynthOptions o;
  o.sequences = std::move(sequences);
  o.frames = frames;
  o.map_frames = map_frames;
  o.stats_frames = 0;
  o.threads = 2;
  return o;
}

}  // namespace semloc::test
