#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace semloc {

// A grayscale texture with its mip-map pyramid (Gaussian pyramid levels), sampled with
// trilinear filtering so that minified textures do not alias into false features.
class Texture {
 public:
  Texture() = default;
  explicit Texture(const cv::Mat& gray8);  // CV_8U; builds the pyramid down to ~4 texels

  int width() const { return levels_.empty() ? 0 : levels_[0].cols; }
  int height() const { return levels_.empty() ? 0 : levels_[0].rows; }
  int levels() const { return static_cast<int>(levels_.size()); }
  const cv::Mat& level(int i) const { return levels_.at(i); }

  // Value in [0, 255] at texture coordinates (u, v) in [0, 1] (clamped; u right, v down) and
  // level of detail `lod` (0 = full resolution, fractional values blend two levels).
  float sample(float u, float v, float lod) const;

 private:
  float bilinear(int level, float u, float v) const;
  std::vector<cv::Mat> levels_;
};

}  // namespace semloc
