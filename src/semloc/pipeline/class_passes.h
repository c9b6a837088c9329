#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "semloc/features/extractor.h"
#include "semloc/semantic/detections.h"
#include "semloc/semantic/labels.h"

namespace semloc {

// How the `pre` mode detects features inside the boxes (the paper masks each class separately
// and matches class by class).
enum class PrePasses {
  kUnion,          // one detection pass in the union of the boxes (semloc before issue 13)
  kPerClassArea,   // one pass per class in use, its budget proportional to its mask's area
  kPerClassFixed,  // one pass per class in use, the same budget for each pass
};
std::string prePassesName(PrePasses p);                // union | per-class | per-class-fixed
PrePasses prePassesFromName(const std::string& name);  // throws OptionError
const std::vector<std::string>& prePassesNames();      // in PrePasses order

// A pass's feature budget: the most features it keeps (0 = no cap) and, for an extractor with
// the dynamic threshold, the count range its threshold aims at.
struct PassBudget {
  int cap = 0;
  int dynamic_min = 0, dynamic_max = 0;
};

// The budget of one per-class pass. kPerClassArea: the extractor's budget (its dynamic range,
// else max_features; none for an extractor with neither) times `area_share`, the pass's mask
// area over the sum of every pass's mask area. kPerClassFixed: `fixed` features (a dynamic
// range of the extractor's min:max proportion up to `fixed`).
PassBudget classPassBudget(const ExtractorOptions& extractor, PrePasses passes, double area_share,
                           int fixed);

// Appends one pass's features `more` (of class `class_id`) to `all`, and as many labels of
// that class to `labels`.
void appendPass(const Features& more, int class_id, Features& all, std::vector<LabelSet>& labels);

// Features of one image detected class by class: one pass of `extractor_options` per class of
// `classes` with a box in `detections`, inside that class's boxes, within the pass's budget
// (the strongest responses kept), each keypoint labelled with its pass's class only. Passes in
// class id order, keypoints in pass order.
Features extractPerClass(const cv::Mat& gray, const std::vector<Detection>& detections,
                         const LabelSet& classes, const ExtractorOptions& extractor_options,
                         PrePasses passes, int fixed_budget, std::vector<LabelSet>& labels);

}  // namespace semloc
