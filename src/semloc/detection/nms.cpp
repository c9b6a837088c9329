#include "semloc/detection/nms.h"

#include <algorithm>

namespace semloc {

std::vector<Detection> nonMaximumSuppression(std::vector<Detection> detections, double iou,
                                             bool class_agnostic) {
  std::stable_sort(detections.begin(), detections.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> kept;
  for (const Detection& d : detections) {
    const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return (class_agnostic || k.class_id == d.class_id) && boxIou(k.box, d.box) > iou;
    });
    if (!suppressed) kept.push_back(d);
  }
  return kept;
}

}  // namespace semloc
