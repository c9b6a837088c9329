#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "semloc/pipeline/relpose_experiment.h"
#include "semloc/pipeline/run_tables.h"
#include "semloc/report/table.h"

namespace semloc {

// The demo's detections (`semloc demo --detections simulated|learned|gt`): where the boxes of the
// maps, the localization and the relative-pose experiment come from.
//   simulated  the dataset's detections.json (the generator's noise model; the default)
//   learned    a detector run on the images (default: the ISS model semloc ships, below)
//   gt         the generator's ground-truth boxes (detections_gt.json)
enum class DemoDetections { kSimulated, kLearned, kGroundTruth };
const std::vector<std::string>& demoDetectionsNames();
DemoDetections demoDetectionsFromName(const std::string& name);  // throws OptionError
std::string demoDetectionsName(DemoDetections d);
// How a table labels them: "simulated", "learned", "ground truth".
std::string demoDetectionsLabel(DemoDetections d);
// The file each sequence folder holds them in: detections.json, detections_learned.json (written
// by detectSequences), detections_gt.json.
std::string demoDetectionsFile(DemoDetections d);

// The ISS detector semloc trains (training/iss_detector) and ships in models/.
inline const char* kIssDetectorModelName = "iss_detector_416x288.onnx";

struct DemoDetectorRun {
  size_t images = 0;
  double seconds = 0, median_ms = 0;
};

// Runs the detector `model` (threads images in parallel) on the undistorted images (gray/) of
// every sequence folder, writing <sequence>/detections_learned.json in the dataset's classes (by
// name). progress(done, total) counts sequences.
DemoDetectorRun detectSequences(const std::filesystem::path& model,
                                const std::vector<std::filesystem::path>& sequence_dirs,
                                int threads,
                                const std::function<void(size_t, size_t)>& progress = {});

// The second pass of --detections learned|gt, evaluated.
struct DemoDetectionsPass {
  std::string label;   // demoDetectionsLabel
  std::string source;  // where the boxes came from (file, detector, time per image)
  LocalizationRuns runs;
  RelposeExperiment relpose;
};

// One table of the simulated pass beside the same table of another detections pass: rows as
// theirs, columns grouped by the tables' columns (modes), each "simulated" then `label`.
Table detectionsComparisonTable(const Table& simulated, const Table& other,
                                const std::string& label);
// The comparison of every simulated table with the other pass's table of the same title.
std::vector<Table> detectionsComparisonTables(const std::vector<Table>& simulated,
                                              const std::vector<Table>& other,
                                              const std::string& label);

}  // namespace semloc
