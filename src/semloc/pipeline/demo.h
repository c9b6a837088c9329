#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/localization/localizer.h"
#include "semloc/map/map_builder.h"
#include "semloc/synth/synth_options.h"

namespace semloc {

// `semloc demo`: the main job. Generates the default synthetic ISS module (a year-0 map survey
// and changed query sessions), builds the full and the semantic map, localizes every query
// sequence in every mode, runs the relative-pose experiment, evaluates and writes the report:
//
//   OUT/dataset/                  the synthetic dataset (docs/DATASET.md)
//   OUT/maps/full.map             every keypoint and landmark (baseline, fallback, exclude-movable)
//   OUT/maps/semantic.map         static classes only (the paper's map; serves `semantic`)
//   OUT/runs/<sequence>/<mode>/   trajectory.txt, frames.csv, summary.json (semloc localize)
//   OUT/results/                  tables (Markdown, CSV, JSON) of localization and relative pose
//   OUT/report/index.html         the self-contained report (figures and images inside it)
//   OUT/demo.json                 settings, inputs and time per stage
//   OUT/<learned|gt>/             --detections learned|gt: maps/, runs/, results/ of the second
//                                 pass (boxes in dataset/<sequence>/detections_learned.json for
//                                 learned)
struct DemoOptions {
  std::filesystem::path out = "semloc-demo";
  bool quick = false;  // >= 60 map frames, td_yaw / iva_kibo_trans / iva_kibo_rot, 15 frames each
  uint64_t seed = 1;
  ChangeLevel changes = ChangeLevel::kHeavy;
  // The maps' extractor and its dynamic detector threshold (keep the count in [min, max] over
  // the masked area; both 0 = the extractor's fixed default threshold; surf only): the paper's,
  // ExtractorOptions::surfDynamic().
  std::string features = ExtractorOptions::surfDynamic().name;
  int dynamic_min = ExtractorOptions::surfDynamic().dynamic_min;
  int dynamic_max = ExtractorOptions::surfDynamic().dynamic_max;
  std::vector<std::string> modes = localizationModeNames();  // every mode
  // Wall textures of the dataset (SynthOptions::texture_dir): "" = the shipped ISS images.
  std::string textures;
  // The learned rows of the relative-pose experiment (XFeat + mutual nearest neighbours on the
  // same pairs) when the model is found (features/model_path.h); left out with a note otherwise.
  bool learned = true;
  std::string model = "";  // the XFeat model file ("" = the model search)
  // The boxes (pipeline/demo_detections.h): simulated (the default: every result is the
  // simulated detector's, comparable with earlier runs), learned or gt. learned and gt run a
  // second pass with those boxes (maps, localization, relative pose) under OUT/<detections>/,
  // and the tables and the report show it beside the simulated pass.
  std::string detections = "simulated";
  std::string detector;      // learned: the ONNX detector ("" = the shipped ISS model)
  int threads = 0;           // 0 = all cores; the results do not depend on it
  bool reuse = false;        // keep OUT/dataset and OUT/maps when their settings match
  std::string command_line;  // shown in the report

  void Check() const;  // throws OptionError
  SynthOptions synthOptions() const;
  MapBuildOptions mapOptions() const;
  nlohmann::json toJson() const;
};

struct DemoStage {
  std::string name;
  double seconds = 0;
};

struct DemoResult {
  std::filesystem::path out, report;
  std::vector<std::string> sequences, modes;
  std::vector<DemoStage> stages;
  double total_seconds = 0;
  std::string tables_markdown;     // localization and relative-pose tables, as printed
  std::vector<std::string> notes;  // what was left out and why (e.g. no XFeat model)
  nlohmann::json toJson() const;
};

// progress(stage, done, total); stages: synth, map full, map semantic, localize, relpose,
// evaluate, report.
using DemoProgress = std::function<void(const std::string&, size_t, size_t)>;

DemoResult runDemo(const DemoOptions& options, const DemoProgress& progress = {});

}  // namespace semloc
