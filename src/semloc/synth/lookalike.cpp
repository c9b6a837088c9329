#include "semloc/synth/lookalike.h"

#include <algorithm>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "semloc/synth/texture_gen.h"

namespace semloc {

nlohmann::json LookAlike::toJson() const {
  return {{"instances", instances}, {"same", same}, {"different", different}};
}

namespace {

// The front texture at about image scale (240 px wide), on a mid-grey margin.
cv::Mat firstView(const cv::Mat& tex) {
  cv::Mat s, out;
  const double f = 240.0 / tex.cols;
  cv::resize(tex, s, cv::Size(), f, std::max(f, 32.0 / tex.rows), cv::INTER_AREA);
  cv::copyMakeBorder(s, out, 24, 24, 24, 24, cv::BORDER_CONSTANT, cv::Scalar(128));
  return out;
}

// A second view: tilted about the vertical axis, 90 % scale, 10 % darker, sensor noise.
cv::Mat secondView(const cv::Mat& view, uint64_t seed) {
  const float w = static_cast<float>(view.cols), h = static_cast<float>(view.rows);
  const cv::Point2f src[] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  const cv::Point2f dst[] = {{0.05f * w, 0.02f * h},
                             {0.92f * w, 0.08f * h},
                             {0.92f * w, 0.92f * h},
                             {0.05f * w, 0.98f * h}};
  cv::Mat out;
  cv::warpPerspective(view, out, cv::getPerspectiveTransform(src, dst), view.size(),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));
  cv::Mat f;
  out.convertTo(f, CV_32F, 0.9);
  SynthRng rng(seed);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) f.at<float>(y, x) += static_cast<float>(gaussian(rng, 2.0));
  f.convertTo(out, CV_8U);
  return out;
}

double matchShare(const Features& a, const Features& b) {
  if (a.size() == 0) return 0;
  if (b.size() < 2) return 0;
  cv::BFMatcher m(a.norm);
  std::vector<std::vector<cv::DMatch>> knn;
  m.knnMatch(a.descriptors, b.descriptors, knn, 2);
  int good = 0;
  for (const auto& k : knn)
    if (k.size() == 2 && k[0].distance < 0.7f * k[1].distance) ++good;
  return static_cast<double>(good) / a.size();
}

}  // namespace

std::map<std::string, LookAlike> lookAlikeness(const SynthWorld& world, const SceneState& state,
                                               const FeatureExtractor& extractor,
                                               int max_instances) {
  std::map<std::string, LookAlike> out;
  for (const std::string kind : {"handrail", "vent", "light", "sign"}) {
    std::vector<Features> first, second;
    for (const SceneObject& o : state.objects) {
      if (o.kind != kind || o.parts.empty() || o.parts[0].tex_front < 0) continue;
      if (static_cast<int>(first.size()) >= max_instances) break;
      const cv::Mat view = firstView(world.textures.at(o.parts[0].tex_front).level(0));
      first.push_back(extractor.extract(view));
      second.push_back(extractor.extract(secondView(view, static_cast<uint64_t>(o.id))));
    }
    LookAlike& r = out[kind];
    r.instances = static_cast<int>(first.size());
    if (first.size() < 2) continue;
    int pairs = 0;
    for (size_t i = 0; i < first.size(); ++i) {
      r.same += matchShare(first[i], second[i]);
      for (size_t j = 0; j < first.size(); ++j)
        if (j != i) {
          r.different += matchShare(first[i], second[j]);
          ++pairs;
        }
    }
    r.same /= static_cast<double>(first.size());
    r.different /= pairs;
  }
  return out;
}

}  // namespace semloc
