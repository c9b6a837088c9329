#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/semantic/detections.h"

namespace semloc {

struct DetectionEvalOptions {
  double iou = 0.5;    // a detection is correct when IoU >= this with an unmatched box
  float score = 0.5f;  // the operating point of precision / recall and the IoU histogram
  int iou_bins = 10;   // histogram bins over [0, 1]

  void Check() const;
};

// Average precision of one class (by name: the estimate's and the ground truth's class sets may
// differ; a ground-truth class the estimate lacks has AP 0).
struct ClassAp {
  std::string name;
  int groundtruth = 0;  // boxes
  int detections = 0;   // all scores
  double ap = 0;        // area under the interpolated precision-recall curve (VOC, all points)
  int tp = 0, fp = 0;   // at the operating score
  double precision = 0, recall = 0;
};

struct DetectionEvaluation {
  DetectionEvalOptions options;
  int images = 0;                // ground-truth images evaluated
  int ignored_images = 0;        // estimate images without ground truth (not counted)
  std::vector<ClassAp> classes;  // ground-truth classes with boxes, ground-truth order
  double map = 0;                // mean AP over them
  // At the operating score, over all classes.
  int tp = 0, fp = 0, fn = 0;
  double precision = 0, recall = 0;
  // Per ground-truth box: its best IoU with a detection of its class at the operating score;
  // counts per bin [k / bins, (k + 1) / bins) (the last bin includes 1).
  std::vector<int> iou_histogram;

  nlohmann::json toJson() const;
  std::string toText() const;
};

// Greedy matching per image and class, detections by descending score, each to the unmatched
// ground-truth box of highest IoU (>= options.iou). Images: those of the ground truth (the
// estimate's are looked up with DetectionSet::find, so bare names match "gray/<name>").
DetectionEvaluation evaluateDetections(const DetectionSet& estimate,
                                       const DetectionSet& groundtruth,
                                       const DetectionEvalOptions& options = {});

}  // namespace semloc
