#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace semloc::test {

// Writes hloc-style HDF5 files with the HDF5 C API (tests only; needs SEMLOC_HAVE_HDF5).
enum class HlocFloat { kFloat32, kFloat16 };
enum class HlocPairForm { kNested, kOld };  // names_to_pair ("a/b") or names_to_pair_old ("a_b")

class HlocWriter {
 public:
  explicit HlocWriter(const std::filesystem::path& path);  // creates (truncates) the file
  ~HlocWriter();
  HlocWriter(const HlocWriter&) = delete;
  HlocWriter& operator=(const HlocWriter&) = delete;

  // A group at `image` (nested at each '/') with keypoints (N x 2), scores (N),
  // descriptors (dim x N, zeros) and image_size (width, height) when width > 0.
  void features(const std::string& image, const std::vector<cv::Point2f>& keypoints,
                cv::Size image_size, HlocFloat type = HlocFloat::kFloat32, int dim = 4);
  // matches0 (int16, -1 for none) and matching_scores0 (float32) at the pair's group.
  void matches(const std::string& name0, const std::string& name1, const std::vector<int>& matches0,
               HlocPairForm form = HlocPairForm::kNested);
  // A numeric dataset of any shape (float32) at `path`, intermediate groups created.
  void dataset(const std::string& path, const std::vector<size_t>& dims,
               const std::vector<float>& values);

 private:
  long long file_ = -1;
};

}  // namespace semloc::test
