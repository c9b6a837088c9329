#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace semloc::test {

// Writes a COLMAP 3.8 database with the SQLite C API and COLMAP's own schema (tables cameras,
// images, keypoints, descriptors, matches, two_view_geometries; tests only).
class ColmapDbWriter {
 public:
  // Creates the file (replacing it), or opens it as it is when `replace` is false.
  explicit ColmapDbWriter(const std::filesystem::path& path, bool replace = true);
  ~ColmapDbWriter();
  ColmapDbWriter(const ColmapDbWriter&) = delete;
  ColmapDbWriter& operator=(const ColmapDbWriter&) = delete;

  void camera(int id, int model_id, int width, int height, const std::vector<double>& params);
  void image(int id, const std::string& name, int camera_id);
  // keypoints: N x C CV_32F (COLMAP's convention), descriptors: N x D CV_8U.
  void features(int image_id, const cv::Mat& keypoints, const cv::Mat& descriptors);
  // The matches of images id0 and id1 (N x 2 CV_32S keypoint rows) into `matches` and, as
  // verified inliers with `config` (2: calibrated), into `two_view_geometries` (what COLMAP's
  // point_triangulator reads); pair_id as COLMAP's (smaller id first, columns swapped to match).
  void matches(int id0, int id1, const cv::Mat& matches, int config = 2);
  void sql(const std::string& statement);  // anything else (broken entries)

 private:
  void* db_ = nullptr;  // sqlite3*
};

// OpenCV's SIFT descriptors (CV_32F, L2 x 512) as COLMAP stores them with L1-root
// normalisation (uint8, 512 x sqrt(L1-normalised), at most 255).
cv::Mat colmapRootSift(const cv::Mat& opencv_sift);

}  // namespace semloc::test
