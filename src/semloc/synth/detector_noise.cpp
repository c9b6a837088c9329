#include "semloc/synth/detector_noise.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "semloc/synth/synth_options.h"
#include "semloc/synth/texture_gen.h"
#include "semloc/util/error.h"

namespace semloc {

void GtBoxOptions::Check() const {
  require(min_visible_fraction >= 0 && min_visible_fraction <= 1,
          "gt boxes: min visible fraction must be in [0, 1]");
  require(min_area_fraction >= 0 && min_area_fraction < 1,
          "gt boxes: min area fraction must be in [0, 1)");
}

void DetectorNoiseOptions::Check() const {
  for (double r :
       {miss_rate, miss_rate_occluded, small_miss_rate, confusion_rate, clutter_confusion})
    require(r >= 0 && r <= 1, "detector noise: rates must be in [0, 1]");
  require(jitter >= 0 && jitter < 1, "detector noise: jitter must be in [0, 1)");
  require(false_positives >= 0 && false_positives < 20,
          "detector noise: false positives per frame must be in [0, 20)");
}

nlohmann::json DetectorNoiseOptions::toJson() const {
  return {{"miss_rate", miss_rate},
          {"miss_rate_occluded", miss_rate_occluded},
          {"small_miss_rate", small_miss_rate},
          {"box_jitter_sigma", jitter},
          {"class_confusion_rate", confusion_rate},
          {"clutter_as_cargo_bag_rate", clutter_confusion},
          {"false_positives_per_frame", false_positives}};
}

std::vector<GtBox> groundTruthBoxes(const cv::Mat& ids, const SceneState& state,
                                    const std::vector<int>& visible,
                                    const std::vector<int>& unoccluded, const GtBoxOptions& opt) {
  struct Extent {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1, n = 0;
  };
  std::map<int, Extent> ext;
  for (int y = 0; y < ids.rows; ++y) {
    const uint16_t* row = ids.ptr<uint16_t>(y);
    for (int x = 0; x < ids.cols; ++x) {
      if (!row[x]) continue;
      Extent& e = ext[row[x]];
      e.x0 = std::min(e.x0, x);
      e.x1 = std::max(e.x1, x);
      e.y0 = std::min(e.y0, y);
      e.y1 = std::max(e.y1, y);
      ++e.n;
    }
  }
  std::vector<GtBox> out;
  const double min_px = opt.min_area_fraction * ids.rows * ids.cols;
  for (const auto& [id, e] : ext) {
    const SceneObject* o = state.find(id);
    if (!o || o->kind == "cable") continue;
    if (!(o->class_id >= 0 || o->kind == "stowage")) continue;
    const int vis = id < static_cast<int>(visible.size()) ? visible[id] : e.n;
    const int unocc = id < static_cast<int>(unoccluded.size()) ? unoccluded[id] : e.n;
    const double frac = unocc > 0 ? static_cast<double>(vis) / unocc : 1.0;
    if (frac < opt.min_visible_fraction || e.n < min_px) continue;
    GtBox b;
    b.object_id = id;
    b.class_id = o->class_id;
    const float x0 = std::max(0.f, e.x0 - 0.5f), y0 = std::max(0.f, e.y0 - 0.5f);
    const float x1 = std::min(static_cast<float>(ids.cols), e.x1 + 0.5f);
    const float y1 = std::min(static_cast<float>(ids.rows), e.y1 + 0.5f);
    b.box = cv::Rect2f(x0, y0, x1 - x0, y1 - y0);
    b.pixels = e.n;
    b.visible_fraction = std::min(1.0, frac);
    out.push_back(b);
  }
  return out;
}

namespace {

Detection jittered(SynthRng& rng, const cv::Rect2f& b, int class_id, float score, double jitter,
                   cv::Size size) {
  float x0 = b.x + static_cast<float>(gaussian(rng, jitter) * b.width);
  float x1 = b.x + b.width + static_cast<float>(gaussian(rng, jitter) * b.width);
  float y0 = b.y + static_cast<float>(gaussian(rng, jitter) * b.height);
  float y1 = b.y + b.height + static_cast<float>(gaussian(rng, jitter) * b.height);
  x0 = std::clamp(x0, 0.f, static_cast<float>(size.width) - 1);
  y0 = std::clamp(y0, 0.f, static_cast<float>(size.height) - 1);
  x1 = std::clamp(x1, x0 + 1, static_cast<float>(size.width));
  y1 = std::clamp(y1, y0 + 1, static_cast<float>(size.height));
  Detection d;
  d.class_id = class_id;
  d.score = score;
  d.box = cv::Rect2f(x0, y0, x1 - x0, y1 - y0);
  return d;
}

}  // namespace

std::vector<Detection> noisyDetections(const std::vector<GtBox>& gt, cv::Size size,
                                       const ClassSet& classes, const DetectorNoiseOptions& opt,
                                       uint64_t frame_seed) {
  std::vector<Detection> out;
  const auto& cls = classes.classes();
  const SemanticClass* bag = classes.findByName("cargo_bag");
  const double area = static_cast<double>(size.width) * size.height;
  for (const GtBox& g : gt) {
    SynthRng rng(mixSeed(frame_seed, 0xDE7, static_cast<uint64_t>(g.object_id)));
    const double small = g.box.area() < 0.01 * area ? opt.small_miss_rate : 0.0;
    const double p_detect =
        g.class_id >= 0 ? (1 - opt.miss_rate) *
                              (1 - opt.miss_rate_occluded * (1 - g.visible_fraction)) * (1 - small)
                        : opt.clutter_confusion;
    if (!chance(rng, p_detect)) continue;
    int c = g.class_id >= 0 ? g.class_id : (bag ? bag->id : 0);
    if (g.class_id >= 0 && cls.size() > 1 && chance(rng, opt.confusion_rate)) {
      int k = uniformInt(rng, 0, static_cast<int>(cls.size()) - 2);
      int j = 0;
      for (const auto& sc : cls) {
        if (sc.id == g.class_id) continue;
        if (j++ == k) {
          c = sc.id;
          break;
        }
      }
    }
    const float score =
        static_cast<float>(g.class_id >= 0 ? uniform(rng, 0.55, 0.98) : uniform(rng, 0.35, 0.7));
    out.push_back(jittered(rng, g.box, c, score, opt.jitter, size));
  }
  // False positives: Poisson number of boxes at random places (normalised coordinates, so the
  // raw and undistorted images agree roughly).
  SynthRng rng(mixSeed(frame_seed, 0xF00));
  int n = 0;
  double p = std::exp(-opt.false_positives), acc = p, u = uniform(rng, 0, 1);
  while (u > acc && n < 20) {
    ++n;
    p *= opt.false_positives / n;
    acc += p;
  }
  for (int i = 0; i < n && !cls.empty(); ++i) {
    const float w = static_cast<float>(uniform(rng, 0.05, 0.25) * size.width);
    const float h = static_cast<float>(uniform(rng, 0.05, 0.25) * size.height);
    const float x = static_cast<float>(uniform(rng, 0, size.width - w));
    const float y = static_cast<float>(uniform(rng, 0, size.height - h));
    Detection d;
    d.class_id = cls[uniformInt(rng, 0, static_cast<int>(cls.size()) - 1)].id;
    d.score = static_cast<float>(uniform(rng, 0.3, 0.6));
    d.box = cv::Rect2f(x, y, w, h);
    out.push_back(d);
  }
  return out;
}

}  // namespace semloc
