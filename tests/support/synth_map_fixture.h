#pragma once

// A synthetic dataset made once in a temporary folder, its query sequences read back and a map
// built from its survey (the default map-building settings): the fixture of the relocalizer's
// accuracy checks. Removed at exit unless SEMLOC_KEEP_TEST_DIRS is set.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "semloc/io/dataset.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/sparse_map.h"
#include "semloc/synth/generator.h"

namespace semloc::test {

struct SynthMapFixture {
  std::filesystem::path dir;
  SparseMap map;
  std::vector<SequenceData> queries;  // in options.sequences order, ground truth required

  SynthMapFixture(const std::string& name, const SynthOptions& options) {
    dir = std::filesystem::temp_directory_path() /
          ("semloc_" + name + "_fixture_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    generateSynthDataset(options, dir);
    for (const auto& s : options.sequences)
      queries.push_back(readSequence(dir / s, {.require_groundtruth = true}));
    SequenceSource src;
    src.dir = dir / kMapSequenceName;
    map = buildMap(loadMapSequence(src), MapBuildOptions{}).map;
  }
  ~SynthMapFixture() {
    if (!std::getenv("SEMLOC_KEEP_TEST_DIRS")) std::filesystem::remove_all(dir);
  }
  SynthMapFixture(const SynthMapFixture&) = delete;
  SynthMapFixture& operator=(const SynthMapFixture&) = delete;
};

}  // namespace semloc::test
