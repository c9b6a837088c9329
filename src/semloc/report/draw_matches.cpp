#include "semloc/report/draw_matches.h"

#include <opencv2/imgproc.hpp>

namespace semloc {

cv::Scalar classColor(int class_id) {
  static const cv::Scalar kPalette[] = {{255, 191, 0},   {0, 215, 255},   {255, 255, 255},
                                        {180, 105, 255}, {0, 165, 255},   {255, 0, 255},
                                        {60, 20, 220},   {147, 20, 255},  {0, 255, 127},
                                        {255, 144, 30},  {128, 128, 240}, {0, 128, 128}};
  return kPalette[static_cast<size_t>(class_id) % std::size(kPalette)];
}

void drawDetections(cv::Mat& bgr, const std::vector<Detection>& detections, const ClassSet& classes,
                    cv::Point offset) {
  for (const auto& d : detections) {
    const cv::Rect r(cvRound(d.box.x) + offset.x, cvRound(d.box.y) + offset.y, cvRound(d.box.width),
                     cvRound(d.box.height));
    const cv::Scalar color = classColor(d.class_id);
    cv::rectangle(bgr, r, color, 2);
    const SemanticClass* c = classes.findById(d.class_id);
    const std::string name = c ? c->name : std::to_string(d.class_id);
    cv::putText(bgr, name, r.tl() + cv::Point(3, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45, color, 1,
                cv::LINE_AA);
  }
}

cv::Mat drawMatches(const cv::Mat& gray_a, const std::vector<cv::KeyPoint>& kp_a,
                    const std::vector<Detection>& det_a, const cv::Mat& gray_b,
                    const std::vector<cv::KeyPoint>& kp_b, const std::vector<Detection>& det_b,
                    const std::vector<cv::DMatch>& matches, const std::vector<char>& inliers,
                    const ClassSet& classes) {
  const int h = std::max(gray_a.rows, gray_b.rows);
  cv::Mat canvas(h, gray_a.cols + gray_b.cols, CV_8UC3, cv::Scalar::all(0));
  cv::Mat left = canvas(cv::Rect(0, 0, gray_a.cols, gray_a.rows));
  cv::Mat right = canvas(cv::Rect(gray_a.cols, 0, gray_b.cols, gray_b.rows));
  cv::cvtColor(gray_a, left, cv::COLOR_GRAY2BGR);
  cv::cvtColor(gray_b, right, cv::COLOR_GRAY2BGR);
  const cv::Point2f off(static_cast<float>(gray_a.cols), 0);
  // Outliers first so that inliers are drawn on top.
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < matches.size(); ++i) {
      const bool inl = inliers.empty() || inliers[i];
      if (inl != (pass == 1)) continue;
      const cv::Scalar color = inl ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 0, 230);
      const cv::Point2f pa = kp_a[matches[i].queryIdx].pt;
      const cv::Point2f pb = kp_b[matches[i].trainIdx].pt + off;
      cv::line(canvas, pa, pb, color, 1, cv::LINE_AA);
      cv::circle(canvas, pa, 3, color, 1, cv::LINE_AA);
      cv::circle(canvas, pb, 3, color, 1, cv::LINE_AA);
    }
  }
  drawDetections(canvas, det_a, classes);
  drawDetections(canvas, det_b, classes, cv::Point(gray_a.cols, 0));
  return canvas;
}

}  // namespace semloc
