#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "semloc/features/surf/integral_image.h"

namespace semloc::surf {

// SURF orientation and descriptor (Bay et al. 2008, sec. 4), with the reference
// implementation's sampling: scale s = 1.2 size / 9; orientation from Haar responses of side
// 4s (rounded to an even number of pixels) at the integer points of a disc of radius 6
// (times s), Gaussian weighted (sigma 2.5), summed in a 60-degree window slid in 5-degree steps;
// descriptor from a window of side 20s around the keypoint, rotated to its orientation and
// resampled (area average) to 21x21 pixels of size s, whose 2x2 differences give dx and dy at
// 20x20 points (Gaussian weighted, sigma 3.3 samples), summed over 4x4 sub-regions of 5x5.
//
// Two ways to build the 21x21 patch:
// - kWindow: as the reference, bilinear resampling of every pixel of the rotated 20s window,
//   then an area resize (cost grows with the square of the scale);
// - kIntegral (default): each patch pixel is the area average of an s x s box centred on the
//   rotated patch point, read from the integral image with sub-pixel (bilinear) corners: a
//   constant cost per keypoint. Exact area averages when upright; the rotated boxes are
//   approximated by axis-aligned ones of the same area otherwise.
enum class PatchSampling { kIntegral, kWindow };

class SurfDescriber {
 public:
  SurfDescriber(bool extended, bool upright, PatchSampling sampling = PatchSampling::kIntegral);

  int size() const { return extended_ ? 128 : 64; }
  bool extended() const { return extended_; }
  bool upright() const { return upright_; }

  // Sets keypoint.angle (degrees, OpenCV convention; 270 when upright). Returns false when the
  // keypoint is too close to the border or too large for an orientation to be sampled (the
  // keypoint is then dropped, as in the reference).
  bool orient(const IntegralImage& integral, cv::KeyPoint& keypoint) const;

  // Writes size() floats (unit L2 norm) describing the keypoint at its angle.
  void describe(const cv::Mat& gray, const IntegralImage& integral, const cv::KeyPoint& keypoint,
                float* out) const;

 private:
  // The 21x21 patch (row-major) of the keypoint.
  void windowPatch(const cv::Mat& gray, const cv::KeyPoint& kp, float* patch) const;
  void integralPatch(const IntegralImage& integral, const cv::KeyPoint& kp, float* patch) const;

  bool extended_, upright_;
  PatchSampling sampling_;
  std::vector<cv::Point> ori_points_;  // disc of radius 6
  std::vector<float> ori_weights_;
  // The sliding window over whole-degree angle bins, by groups of consecutive bins that every
  // window holds whole: the group of each bin, and each window's first group and group count.
  std::vector<uint8_t> ori_group_;  // 360 bins
  std::vector<std::pair<int, int>> ori_windows_;
  int ori_groups_ = 0;
  float desc_weights_[20 * 20];
};

}  // namespace semloc::surf
