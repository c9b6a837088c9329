#include "semloc/features/xfeat/xfeat_decode.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "semloc/util/error.h"

namespace semloc::xfeat {

void DecodeOptions::Check() const {
  require(top_k >= 1, "xfeat: top_k must be >= 1");
  require(threshold >= 0 && threshold < 1, "xfeat: threshold must be in [0, 1)");
  require(nms_kernel >= 1 && nms_kernel % 2 == 1, "xfeat: nms_kernel must be odd and >= 1");
}

cv::Mat keypointHeatmap(const NetworkOutput& out) {
  constexpr int kPositions = kCell * kCell;
  cv::Mat heat(kInputHeight, kInputWidth, CV_32F);
  for (int cy = 0; cy < kGridHeight; ++cy)
    for (int cx = 0; cx < kGridWidth; ++cx) {
      const int cell = cy * kGridWidth + cx;
      float m = -std::numeric_limits<float>::infinity();
      for (int c = 0; c <= kPositions; ++c) m = std::max(m, out.logits.at<float>(c, cell));
      float e[kPositions + 1], sum = 0;
      for (int c = 0; c <= kPositions; ++c)
        sum += e[c] = std::exp(out.logits.at<float>(c, cell) - m);
      for (int c = 0; c < kPositions; ++c)
        heat.at<float>(cy * kCell + c / kCell, cx * kCell + c % kCell) = e[c] / sum;
    }
  return heat;
}

float sampleGrid(const float* grid, cv::Point2f p) {
  // grid_sample(align_corners=False) of normalised 2x/(W-1)-1: u = x * Wg / (W-1) - 0.5.
  const float u = p.x * kGridWidth / (kInputWidth - 1) - 0.5f;
  const float v = p.y * kGridHeight / (kInputHeight - 1) - 0.5f;
  const float uc = std::clamp(u, 0.f, kGridWidth - 1.f), vc = std::clamp(v, 0.f, kGridHeight - 1.f);
  const int x0 = std::min(static_cast<int>(uc), kGridWidth - 2);
  const int y0 = std::min(static_cast<int>(vc), kGridHeight - 2);
  const float ax = uc - x0, ay = vc - y0;
  const float* r0 = grid + y0 * kGridWidth;
  const float* r1 = r0 + kGridWidth;
  return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x0 + 1]) +
         ay * ((1 - ax) * r1[x0] + ax * r1[x0 + 1]);
}

std::vector<Keypoint> detectKeypoints(const NetworkOutput& out, const cv::Mat& valid,
                                      const DecodeOptions& options) {
  options.Check();
  const cv::Mat heat = keypointHeatmap(out);
  cv::Mat local_max;
  cv::dilate(heat, local_max,
             cv::getStructuringElement(cv::MORPH_RECT, {options.nms_kernel, options.nms_kernel}),
             {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  const float* reliability = out.reliability.ptr<float>(0);
  std::vector<Keypoint> kps;
  for (int y = 0; y < heat.rows; ++y) {
    const float* h = heat.ptr<float>(y);
    const float* m = local_max.ptr<float>(y);
    const uchar* ok = valid.empty() ? nullptr : valid.ptr<uchar>(y);
    for (int x = 0; x < heat.cols; ++x) {
      if (h[x] <= options.threshold || h[x] < m[x] || (ok && !ok[x])) continue;
      const cv::Point2f pt(static_cast<float>(x), static_cast<float>(y));
      kps.push_back({pt, h[x] * sampleGrid(reliability, pt)});
    }
  }
  // Stable: equal scores keep the row-major order, so the result does not depend on anything else.
  std::stable_sort(kps.begin(), kps.end(),
                   [](const Keypoint& a, const Keypoint& b) { return a.score > b.score; });
  if (kps.size() > static_cast<size_t>(options.top_k)) kps.resize(options.top_k);
  return kps;
}

cv::Mat sampleDescriptors(const NetworkOutput& out, const std::vector<cv::Point2f>& pixels) {
  const int cells = kGridWidth * kGridHeight;
  // The dense map normalised per cell, as 64 channel planes.
  cv::Mat dense = out.descriptors.clone();
  for (int c = 0; c < cells; ++c) {
    double n = 0;
    for (int d = 0; d < kDescriptorSize; ++d) n += dense.at<float>(d, c) * dense.at<float>(d, c);
    const float inv = n > 0 ? static_cast<float>(1.0 / std::sqrt(n)) : 0.f;
    for (int d = 0; d < kDescriptorSize; ++d) dense.at<float>(d, c) *= inv;
  }
  cv::Mat desc(static_cast<int>(pixels.size()), kDescriptorSize, CV_32F);
  for (int i = 0; i < desc.rows; ++i) {
    float* row = desc.ptr<float>(i);
    double n = 0;
    for (int d = 0; d < kDescriptorSize; ++d) {
      row[d] = sampleGrid(dense.ptr<float>(d), pixels[i]);
      n += static_cast<double>(row[d]) * row[d];
    }
    const float inv = n > 0 ? static_cast<float>(1.0 / std::sqrt(n)) : 0.f;
    for (int d = 0; d < kDescriptorSize; ++d) row[d] *= inv;
  }
  return desc;
}

}  // namespace semloc::xfeat
