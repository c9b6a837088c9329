#include "semloc/pipeline/class_passes.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "semloc/util/error.h"

namespace semloc {

const std::vector<std::string>& prePassesNames() {
  static const std::vector<std::string> names = {"union", "per-class", "per-class-fixed"};
  return names;
}

std::string prePassesName(PrePasses p) { return prePassesNames().at(static_cast<size_t>(p)); }

PrePasses prePassesFromName(const std::string& name) {
  const auto& names = prePassesNames();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<PrePasses>(i);
  throw OptionError("unknown pre pass rule '" + name + "' (union | per-class | per-class-fixed)");
}

PassBudget classPassBudget(const ExtractorOptions& e, PrePasses passes, double area_share,
                           int fixed) {
  PassBudget b;
  auto scaled = [](int n, double s) { return std::max(1, static_cast<int>(std::lround(n * s))); };
  if (passes == PrePasses::kPerClassFixed) {
    b.cap = fixed;
    if (e.dynamic()) {
      b.dynamic_max = fixed;
      b.dynamic_min = std::min(fixed, scaled(e.dynamic_min, double(fixed) / e.dynamic_max));
    }
    return b;
  }
  if (e.dynamic()) {
    b.dynamic_max = b.cap = scaled(e.dynamic_max, area_share);
    b.dynamic_min = std::min(b.dynamic_max, scaled(e.dynamic_min, area_share));
  } else if (e.max_features > 0) {
    b.cap = scaled(e.max_features, area_share);
  }
  return b;
}

namespace {

// Keeps the `cap` strongest keypoints (ties: the earlier one), in their original order.
void keepStrongest(Features& f, int cap) {
  if (cap <= 0 || static_cast<int>(f.size()) <= cap) return;
  std::vector<int> order(f.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return f.keypoints[a].response > f.keypoints[b].response; });
  order.resize(cap);
  std::sort(order.begin(), order.end());
  Features out;
  out.norm = f.norm;
  out.descriptors = cv::Mat(cap, f.descriptors.cols, f.descriptors.type());
  for (int i = 0; i < cap; ++i) {
    out.keypoints.push_back(f.keypoints[order[i]]);
    f.descriptors.row(order[i]).copyTo(out.descriptors.row(i));
  }
  f = std::move(out);
}

}  // namespace

void appendPass(const Features& more, int class_id, Features& all, std::vector<LabelSet>& labels) {
  all.norm = more.norm;
  if (all.descriptors.rows == 0)
    all.descriptors = more.descriptors.clone();
  else if (more.descriptors.rows > 0)
    cv::vconcat(all.descriptors, more.descriptors, all.descriptors);
  all.keypoints.insert(all.keypoints.end(), more.keypoints.begin(), more.keypoints.end());
  labels.insert(labels.end(), more.size(), LabelSet::of(class_id));
}

Features extractPerClass(const cv::Mat& gray, const std::vector<Detection>& detections,
                         const LabelSet& classes, const ExtractorOptions& extractor_options,
                         PrePasses passes, int fixed_budget, std::vector<LabelSet>& labels) {
  require(passes != PrePasses::kUnion, "extractPerClass: per-class pass rules only");
  std::vector<int> ids;
  std::vector<cv::Mat> masks;
  std::vector<double> areas;
  for (const int c : classes.ids()) {
    cv::Mat m = maskForClass(detections, gray.size(), c);
    const int area = cv::countNonZero(m);
    if (area == 0) continue;
    ids.push_back(c);
    masks.push_back(std::move(m));
    areas.push_back(area);
  }
  labels.clear();
  // No box of any class: nothing to detect (an empty mask, as the union rule's).
  if (ids.empty())
    return createExtractor(extractor_options)->extract(gray, cv::Mat::zeros(gray.size(), CV_8U));
  const double total = std::accumulate(areas.begin(), areas.end(), 0.0);
  Features all;
  for (size_t i = 0; i < ids.size(); ++i) {
    const PassBudget b = classPassBudget(extractor_options, passes, areas[i] / total, fixed_budget);
    ExtractorOptions pass = extractor_options;
    if (pass.dynamic()) {
      pass.dynamic_min = b.dynamic_min;
      pass.dynamic_max = b.dynamic_max;
    }
    Features f = createExtractor(pass)->extract(gray, masks[i]);
    // Sub-pixel refinement can move a keypoint just outside its box: keep those inside.
    const std::vector<LabelSet> in = labelKeypoints(f.keypoints, detections, LabelSet::of(ids[i]));
    Features kept;
    kept.norm = f.norm;
    kept.descriptors = cv::Mat(0, f.descriptors.cols, f.descriptors.type());
    for (size_t k = 0; k < in.size(); ++k)
      if (in[k]) {
        kept.keypoints.push_back(f.keypoints[k]);
        kept.descriptors.push_back(f.descriptors.row(static_cast<int>(k)));
      }
    keepStrongest(kept, b.cap);
    appendPass(kept, ids[i], all, labels);
  }
  return all;
}

}  // namespace semloc
