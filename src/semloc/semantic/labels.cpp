#include "semloc/semantic/labels.h"

#include <algorithm>
#include <cmath>

namespace semloc {

namespace {
bool passes(const std::optional<LabelSet>& filter, int class_id) {
  return !filter || filter->has(class_id);
}

bool contains(const cv::Rect2f& r, const cv::Point2f& p) {
  return p.x >= r.x && p.x <= r.x + r.width && p.y >= r.y && p.y <= r.y + r.height;
}
}  // namespace

LabelSet labelsAt(const cv::Point2f& p, const std::vector<Detection>& detections,
                  const std::optional<LabelSet>& class_filter) {
  LabelSet s;
  for (const auto& d : detections)
    if (passes(class_filter, d.class_id) && contains(d.box, p)) s.set(d.class_id);
  return s;
}

std::vector<LabelSet> labelKeypoints(const std::vector<cv::KeyPoint>& keypoints,
                                     const std::vector<Detection>& detections,
                                     const std::optional<LabelSet>& class_filter) {
  std::vector<LabelSet> out(keypoints.size());
  for (size_t i = 0; i < keypoints.size(); ++i)
    out[i] = labelsAt(keypoints[i].pt, detections, class_filter);
  return out;
}

cv::Mat maskFromDetections(const std::vector<Detection>& detections, cv::Size size,
                           const std::optional<LabelSet>& class_filter) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  for (const auto& d : detections) {
    if (!passes(class_filter, d.class_id)) continue;
    // Pixel (u, v) is inside when its centre lies in the box.
    const int x0 = std::max(0, static_cast<int>(std::ceil(d.box.x)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(d.box.y)));
    const int x1 = std::min(size.width - 1, static_cast<int>(std::floor(d.box.x + d.box.width)));
    const int y1 = std::min(size.height - 1, static_cast<int>(std::floor(d.box.y + d.box.height)));
    if (x1 < x0 || y1 < y0) continue;
    mask(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)).setTo(255);
  }
  return mask;
}

cv::Mat maskForClass(const std::vector<Detection>& detections, cv::Size size, int class_id) {
  return maskFromDetections(detections, size, LabelSet::of(class_id));
}

}  // namespace semloc
