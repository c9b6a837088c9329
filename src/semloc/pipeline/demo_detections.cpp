#include "semloc/pipeline/demo_detections.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "semloc/detection/detect_images.h"
#include "semloc/semantic/detections.h"
#include "semloc/util/error.h"
#include "semloc/util/statistics.h"

namespace semloc {

namespace fs = std::filesystem;

const std::vector<std::string>& demoDetectionsNames() {
  static const std::vector<std::string> n = {"simulated", "learned", "gt"};
  return n;
}

DemoDetections demoDetectionsFromName(const std::string& name) {
  if (name == "simulated") return DemoDetections::kSimulated;
  if (name == "learned") return DemoDetections::kLearned;
  if (name == "gt") return DemoDetections::kGroundTruth;
  throw OptionError("demo: --detections must be simulated | learned | gt, got '" + name + "'");
}

std::string demoDetectionsName(DemoDetections d) {
  return demoDetectionsNames()[static_cast<size_t>(d)];
}

std::string demoDetectionsLabel(DemoDetections d) {
  return d == DemoDetections::kGroundTruth ? "ground truth" : demoDetectionsName(d);
}

std::string demoDetectionsFile(DemoDetections d) {
  switch (d) {
    case DemoDetections::kLearned:
      return "detections_learned.json";
    case DemoDetections::kGroundTruth:
      return "detections_gt.json";
    default:
      return "detections.json";
  }
}

DemoDetectorRun detectSequences(const fs::path& model, const std::vector<fs::path>& sequence_dirs,
                                int threads, const std::function<void(size_t, size_t)>& progress) {
  DetectorOptions d;
  d.model = model;
  d.threads = std::max(1, threads);
  DemoDetectorRun out;
  std::vector<double> ms;
  for (size_t i = 0; i < sequence_dirs.size(); ++i) {
    const fs::path& dir = sequence_dirs[i];
    std::vector<DetectImage> gray;
    for (const DetectImage& im : listDetectImages(dir))
      if (im.key.rfind("gray/", 0) == 0) gray.push_back(im);
    const DetectRun run = detectImages(d, gray);
    // The dataset's classes: those of its ground truth.
    const ClassSet classes = loadDetections(dir / "detections_gt.json").classes;
    DetectionSet set = toClassSet(run.detections, classes);
    saveDetections(dir / demoDetectionsFile(DemoDetections::kLearned), set);
    out.images += gray.size();
    out.seconds += run.wall_seconds;
    ms.insert(ms.end(), run.ms.begin(), run.ms.end());
    if (progress) progress(i + 1, sequence_dirs.size());
  }
  out.median_ms = ms.empty() ? 0 : median(ms);
  return out;
}

Table detectionsComparisonTable(const Table& simulated, const Table& other,
                                const std::string& label) {
  Table t;
  t.title = simulated.title + ": simulated and " + label + " detections";
  t.row_header = simulated.row_header;
  std::vector<std::string> labels;  // the other table's columns by label
  for (size_t c = 0; c < other.columns.size(); ++c) labels.push_back(other.columnLabel(c));
  for (size_t c = 0; c < simulated.columns.size(); ++c)
    for (const std::string& src : {std::string("simulated"), label}) {
      t.columns.push_back(src);
      t.groups.push_back(simulated.columnLabel(c));
    }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t r = 0; r < simulated.row_names.size(); ++r) {
    const auto row =
        std::find(other.row_names.begin(), other.row_names.end(), simulated.row_names[r]);
    std::vector<double> v;
    for (size_t c = 0; c < simulated.columns.size(); ++c) {
      v.push_back(simulated.cells[r][c].value);
      const auto col = std::find(labels.begin(), labels.end(), simulated.columnLabel(c));
      const bool have = row != other.row_names.end() && col != labels.end();
      v.push_back(have ? other
                             .cells[static_cast<size_t>(row - other.row_names.begin())]
                                   [static_cast<size_t>(col - labels.begin())]
                             .value
                       : nan);
    }
    t.addRow(simulated.row_names[r], v);
  }
  return t;
}

std::vector<Table> detectionsComparisonTables(const std::vector<Table>& simulated,
                                              const std::vector<Table>& other,
                                              const std::string& label) {
  std::vector<Table> out;
  for (const Table& a : simulated)
    for (const Table& b : other)
      if (b.title == a.title) out.push_back(detectionsComparisonTable(a, b, label));
  return out;
}

}  // namespace semloc
