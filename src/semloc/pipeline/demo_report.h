#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "semloc/io/dataset.h"
#include "semloc/localization/sequence_localizer.h"
#include "semloc/map/sparse_map.h"
#include "semloc/pipeline/demo.h"
#include "semloc/pipeline/demo_detections.h"
#include "semloc/pipeline/relpose_experiment.h"
#include "semloc/pipeline/run_tables.h"
#include "semloc/report/figures.h"

namespace semloc {

// What the demo's report shows; the demo fills it from its outputs.
struct DemoReportInputs {
  DemoOptions options;
  std::vector<DemoStage> stages;
  nlohmann::json scene;                   // dataset/scene.json
  nlohmann::json full_map, semantic_map;  // mapInfo() of both maps
  std::filesystem::path dataset_dir;      // for the ground-truth trajectories
  LocalizationRuns runs;                  // evaluated localization runs
  RelposeExperiment relpose;              // the relative-pose experiment
  // The learned rows (XFeat + mutual nearest neighbours on the same pairs), when the model was
  // found; `learned_note` says why they are absent otherwise.
  std::optional<RelposeExperiment> relpose_learned;
  std::string learned_note;
  // --detections learned|gt: the second pass, shown beside the simulated one.
  std::optional<DemoDetectionsPass> detections_pass;
  std::string trajectory_sequence = "td_yaw";  // the x/y/z and yaw figures (the paper's tb_yaw)
  std::vector<MatchFigureInput> match_figures;
};

// One localized sequence in one mode (the demo keeps them for the match pictures).
struct DemoRun {
  std::string mode;
  size_t sequence = 0;  // index into the demo's sequences
  SequenceLocalization result;
};

// The demo's localizer settings for a mode (defaults, seeded).
// learned: the map's extractor is learned (xfeat): mutual nearest neighbours, no ratio test.
LocalizerOptions demoLocalizerOptions(uint64_t seed, const std::string& mode, bool learned = false);

// The report's match pictures: for baseline and semantic (when run), the best frame (within the
// bounds, most inliers) and the worst (largest error among localized frames, else the frame with
// the most matches), localized again with the matches kept (same seed as in the run).
// `semantic` runs on the semantic map, every other mode on the full one.
std::vector<MatchFigureInput> demoMatchFigures(const std::vector<std::string>& modes, uint64_t seed,
                                               const SparseMap& full, const SparseMap& semantic,
                                               const std::filesystem::path& survey_dir,
                                               const std::vector<SequenceData>& sequences,
                                               const std::vector<DemoRun>& runs);

// Where `semantic` beats `baseline` and where it loses, in words (the report's and the
// terminal's summary): per sequence, success rate and APE median of both.
std::string semanticVersusBaseline(const LocalizationRuns& runs);

// Writes the self-contained HTML report (inputs, tables, figures, match images, timings).
void writeDemoReport(const DemoReportInputs& inputs, const std::filesystem::path& html_path);

}  // namespace semloc
