#include "semloc/synth/texture.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "semloc/util/error.h"

namespace semloc {

Texture::Texture(const cv::Mat& gray8) {
  if (gray8.empty() || gray8.type() != CV_8U) throw InputError("texture: expected an 8-bit image");
  levels_.push_back(gray8.clone());
  while (levels_.back().cols >= 8 && levels_.back().rows >= 8) {
    cv::Mat down;
    cv::pyrDown(levels_.back(), down);
    levels_.push_back(down);
  }
}

float Texture::bilinear(int level, float u, float v) const {
  const cv::Mat& m = levels_[level];
  const float x = std::clamp(u, 0.f, 1.f) * m.cols - 0.5f;
  const float y = std::clamp(v, 0.f, 1.f) * m.rows - 0.5f;
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, m.cols - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, m.rows - 1);
  const int x1 = std::min(x0 + 1, m.cols - 1);
  const int y1 = std::min(y0 + 1, m.rows - 1);
  const float fx = std::clamp(x - x0, 0.f, 1.f);
  const float fy = std::clamp(y - y0, 0.f, 1.f);
  const uint8_t* r0 = m.ptr<uint8_t>(y0);
  const uint8_t* r1 = m.ptr<uint8_t>(y1);
  const float a = r0[x0] + fx * (r0[x1] - r0[x0]);
  const float b = r1[x0] + fx * (r1[x1] - r1[x0]);
  return a + fy * (b - a);
}

float Texture::sample(float u, float v, float lod) const {
  if (levels_.empty()) return 128.f;
  const float max_lod = static_cast<float>(levels_.size() - 1);
  lod = std::clamp(lod, 0.f, max_lod);
  const int l0 = static_cast<int>(lod);
  const float f = lod - l0;
  const float a = bilinear(l0, u, v);
  if (f < 1e-3f || l0 + 1 >= static_cast<int>(levels_.size())) return a;
  return a + f * (bilinear(l0 + 1, u, v) - a);
}

}  // namespace semloc
