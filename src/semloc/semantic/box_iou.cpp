#include "semloc/semantic/box_iou.h"

#include <algorithm>

namespace semloc {

double boxIou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const double iw = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double ih = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  if (iw <= 0 || ih <= 0) return 0;
  const double inter = iw * ih;
  const double uni = double(a.area()) + double(b.area()) - inter;
  return uni > 0 ? inter / uni : 0;
}

}  // namespace semloc
