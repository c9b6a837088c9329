#include "semloc/evaluation/detection_metrics.h"

#include <algorithm>
#include <iomanip>
#include <map>
#include <sstream>

#include "semloc/semantic/box_iou.h"
#include "semloc/util/error.h"

namespace semloc {

void DetectionEvalOptions::Check() const {
  require(iou > 0 && iou <= 1, "eval: --iou must be in (0, 1]");
  require(score >= 0 && score <= 1, "eval: --score must be in [0, 1]");
  require(iou_bins >= 1 && iou_bins <= 100, "eval: IoU histogram bins must be in [1, 100]");
}

namespace {

struct Scored {
  float score;
  bool tp;
};

// Boxes of one class in one image.
struct ImageClass {
  std::vector<cv::Rect2f> gt;
  std::vector<Detection> est;
};

// Detections matched greedily; appends (score, tp) per detection.
void matchImage(const ImageClass& ic, double iou, std::vector<Scored>& out) {
  std::vector<Detection> est = ic.est;
  std::stable_sort(est.begin(), est.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<bool> used(ic.gt.size(), false);
  for (const Detection& d : est) {
    int best = -1;
    double best_iou = iou;
    for (size_t g = 0; g < ic.gt.size(); ++g) {
      const double v = boxIou(d.box, ic.gt[g]);
      if (!used[g] && v >= best_iou) {
        best = static_cast<int>(g);
        best_iou = v;
      }
    }
    if (best >= 0) used[best] = true;
    out.push_back({d.score, best >= 0});
  }
}

// VOC all-point AP: area under the precision envelope over recall.
double averagePrecision(std::vector<Scored> s, int positives) {
  if (positives == 0) return 0;
  std::stable_sort(s.begin(), s.end(),
                   [](const Scored& a, const Scored& b) { return a.score > b.score; });
  std::vector<double> prec, rec;
  int tp = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    tp += s[i].tp;
    prec.push_back(double(tp) / double(i + 1));
    rec.push_back(double(tp) / positives);
  }
  for (int i = static_cast<int>(prec.size()) - 2; i >= 0; --i)
    prec[i] = std::max(prec[i], prec[i + 1]);
  double ap = 0, last_r = 0;
  for (size_t i = 0; i < prec.size(); ++i) {
    ap += (rec[i] - last_r) * prec[i];
    last_r = rec[i];
  }
  return ap;
}

}  // namespace

DetectionEvaluation evaluateDetections(const DetectionSet& estimate,
                                       const DetectionSet& groundtruth,
                                       const DetectionEvalOptions& options) {
  options.Check();
  DetectionEvaluation ev;
  ev.options = options;
  ev.iou_histogram.assign(options.iou_bins, 0);
  // The estimate's class ids by name, in the ground truth's ids.
  std::map<int, int> est_to_gt;
  for (const auto& c : estimate.classes.classes())
    if (const SemanticClass* g = groundtruth.classes.findByName(c.name)) est_to_gt[c.id] = g->id;
  std::map<int, std::vector<Scored>> all, operating;
  std::map<int, int> positives, detections;
  for (const auto& [key, gt_boxes] : groundtruth.images) {
    ++ev.images;
    std::map<int, ImageClass> per;
    for (const Detection& g : gt_boxes) {
      per[g.class_id].gt.push_back(g.box);
      ++positives[g.class_id];
    }
    for (const Detection& d : estimate.find(key)) {
      const auto it = est_to_gt.find(d.class_id);
      if (it == est_to_gt.end()) continue;  // a class the ground truth does not have
      Detection m = d;
      m.class_id = it->second;
      per[m.class_id].est.push_back(m);
      ++detections[m.class_id];
    }
    for (auto& [c, ic] : per) {
      matchImage(ic, options.iou, all[c]);
      ImageClass at = ic;
      at.est.erase(std::remove_if(at.est.begin(), at.est.end(),
                                  [&](const Detection& d) { return d.score < options.score; }),
                   at.est.end());
      matchImage(at, options.iou, operating[c]);
      for (const cv::Rect2f& g : ic.gt) {
        double best = 0;
        for (const Detection& d : at.est) best = std::max(best, boxIou(d.box, g));
        const int bin = std::min(options.iou_bins - 1, static_cast<int>(best * options.iou_bins));
        ++ev.iou_histogram[bin];
      }
    }
  }
  for (const auto& [key, dets] : estimate.images)
    if (!groundtruth.contains(key)) ++ev.ignored_images;
  for (const auto& c : groundtruth.classes.classes()) {
    if (positives[c.id] == 0) continue;
    ClassAp a;
    a.name = c.name;
    a.groundtruth = positives[c.id];
    a.detections = detections[c.id];
    a.ap = averagePrecision(all[c.id], a.groundtruth);
    for (const Scored& s : operating[c.id]) (s.tp ? a.tp : a.fp)++;
    a.precision = a.tp + a.fp > 0 ? double(a.tp) / (a.tp + a.fp) : 0;
    a.recall = double(a.tp) / a.groundtruth;
    ev.tp += a.tp;
    ev.fp += a.fp;
    ev.fn += a.groundtruth - a.tp;
    ev.map += a.ap;
    ev.classes.push_back(a);
  }
  // Detections of ground-truth classes without any ground-truth box are false positives too.
  for (const auto& [c, scored] : operating)
    if (positives[c] == 0) ev.fp += static_cast<int>(scored.size());
  if (!ev.classes.empty()) ev.map /= static_cast<double>(ev.classes.size());
  ev.precision = ev.tp + ev.fp > 0 ? double(ev.tp) / (ev.tp + ev.fp) : 0;
  ev.recall = ev.tp + ev.fn > 0 ? double(ev.tp) / (ev.tp + ev.fn) : 0;
  return ev;
}

nlohmann::json DetectionEvaluation::toJson() const {
  nlohmann::json cls = nlohmann::json::array();
  for (const ClassAp& a : classes)
    cls.push_back({{"class", a.name},
                   {"groundtruth", a.groundtruth},
                   {"detections", a.detections},
                   {"ap", a.ap},
                   {"tp", a.tp},
                   {"fp", a.fp},
                   {"precision", a.precision},
                   {"recall", a.recall}});
  return {{"options", {{"iou", options.iou}, {"score", options.score}}},
          {"images", images},
          {"ignored_images", ignored_images},
          {"classes", cls},
          {"map", map},
          {"tp", tp},
          {"fp", fp},
          {"fn", fn},
          {"precision", precision},
          {"recall", recall},
          {"iou_histogram", iou_histogram}};
}

std::string DetectionEvaluation::toText() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3);
  o << "images " << images << " (estimate images without ground truth: " << ignored_images
    << "), AP at IoU " << options.iou << "\n";
  o << "class            gt   det     AP   prec  recall (score >= " << options.score << ")\n";
  for (const ClassAp& a : classes)
    o << std::left << std::setw(14) << a.name << std::right << std::setw(5) << a.groundtruth
      << std::setw(6) << a.detections << std::setw(7) << a.ap << std::setw(7) << a.precision
      << std::setw(8) << a.recall << "\n";
  o << "mAP@" << options.iou << " " << map << "\n";
  o << "at score >= " << options.score << ": precision " << precision << ", recall " << recall
    << " (tp " << tp << ", fp " << fp << ", fn " << fn << ")\n";
  o << "IoU of each ground-truth box with its best detection:";
  const int bins = static_cast<int>(iou_histogram.size());
  for (int b = 0; b < bins; ++b)
    o << (b ? ", " : " ") << std::setprecision(1) << double(b) / bins << ".."
      << double(b + 1) / bins << ": " << iou_histogram[b];
  o << "\n";
  return o.str();
}

}  // namespace semloc
