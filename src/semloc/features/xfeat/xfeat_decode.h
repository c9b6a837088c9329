#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "semloc/features/xfeat/xfeat_model.h"

namespace semloc::xfeat {

// XFeat's keypoint rule on one network output, in the network's 640x480 pixels.
struct DecodeOptions {
  int top_k = 4096;  // keep the N best (score = heat map x reliability)
  // Heat-map value a peak must exceed: 0.005, SuperPoint's setting in the paper's SuperGlue
  // configuration, so that top_k is the budget that binds at 640x480. XFeat's reference code uses
  // 0.05, which keeps only ~2,900 peaks on the 780x620 ISS images fitted to 604x480
  // (docs/RESULTS.md, issue 15).
  float threshold = 0.005f;
  int nms_kernel = 5;  // a peak is the maximum of its kernel x kernel window

  void Check() const;  // throws OptionError
};

// The keypoint heat map, CV_32F 480x640: softmax over the 65 logits of each cell, the dustbin
// dropped, the 64 probabilities laid out as the cell's 8x8 pixels (pixel shuffle).
cv::Mat keypointHeatmap(const NetworkOutput& out);

// Bilinear sample of a 60x80 grid (one row of cells, as NetworkOutput) at a network pixel, in
// XFeat's convention (grid_sample, align_corners false, on 640x480 coordinates), clamped.
float sampleGrid(const float* grid, cv::Point2f pixel);

// Peaks of the heat map (kernel x kernel maxima above the threshold) where `valid` (CV_8U
// 480x640, non-zero = allowed; empty = everywhere) allows them, scored by heat x reliability and
// sorted best first (ties: row-major position), at most top_k.
struct Keypoint {
  cv::Point2f pt;  // network pixels
  float score = 0;
};
std::vector<Keypoint> detectKeypoints(const NetworkOutput& out, const cv::Mat& valid,
                                      const DecodeOptions& options);

// The 64-D descriptors at network pixels: the dense map L2-normalised per cell, bilinearly
// sampled, normalised again. CV_32F, one row per point.
cv::Mat sampleDescriptors(const NetworkOutput& out, const std::vector<cv::Point2f>& pixels);

}  // namespace semloc::xfeat
