#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace semloc {

// hloc's (Hierarchical-Localization) feature and match files, read with the HDF5 C API
// (Debian's libhdf5-dev; without it semloc builds with SEMLOC_HAVE_HDF5=0 and every reader
// throws an InputError saying what to install).
//
// features.h5: one group per image, at the image's name relative to the image folder (a '/' in
//   the name makes nested groups), holding `keypoints` (N x 2 floats, float32 or float16),
//   `scores` (N), `descriptors` (D x N) and `image_size` (width, height). hloc's keypoints put
//   the centre of the top-left pixel at (0, 0) (its extractor rescales with (x + .5) * s - .5,
//   and its COLMAP export adds 0.5): the same convention as OpenCV's and semloc's keypoints, so
//   they are used as they are.
// matches.h5: one group per pair, named as hloc's names_to_pair writes it today: each name with
//   its '/' replaced by '-', joined by '/' (so a group per first image holding a group per second
//   image), with `matches0` (N0 integers, the index of the matched keypoint of the second image,
//   -1 for none; int16 in hloc) and `matching_scores0` (N0 floats). Also read: the pair stored
//   the other way round (hloc matches each unordered pair once), and the old flat form that
//   joined the names with '_' (names_to_pair_old), in either order.

// Whether this build reads HDF5 files.
bool hlocSupport();

// hloc's pair group names: "a-b.png/c-d.png" (today's) and "a-b.png_c-d.png" (old).
std::string hlocPairName(const std::string& name0, const std::string& name1);
std::string hlocPairNameOld(const std::string& name0, const std::string& name1);

struct HlocKeypoints {
  std::vector<cv::Point2f> points;     // pixels, (0, 0) = centre of the top-left pixel
  std::vector<float> scores;           // empty when the group has no `scores`
  std::optional<cv::Size> image_size;  // from `image_size` when present
};

struct HlocMatches {
  // queryIdx: keypoint of name0, trainIdx: keypoint of name1 (in the order asked for), distance:
  // 1 - matching score (0 when the file has no scores).
  std::vector<cv::DMatch> matches;
  std::string group;      // the group read
  bool reversed = false;  // the file stores the pair as (name1, name0)
};

// An open features.h5. Throws InputError naming the file: missing, not HDF5 or corrupt.
class HlocFeaturesFile {
 public:
  explicit HlocFeaturesFile(const std::filesystem::path& path);
  ~HlocFeaturesFile();
  HlocFeaturesFile(const HlocFeaturesFile&) = delete;
  HlocFeaturesFile& operator=(const HlocFeaturesFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  bool contains(const std::string& image) const;
  // Throws InputError naming the file and the image: no group, no `keypoints`, a shape other
  // than N x 2, a non-finite coordinate, `scores` of another length, an unreadable dataset.
  HlocKeypoints keypoints(const std::string& image) const;

 private:
  std::filesystem::path path_;
  int64_t file_ = -1;  // hid_t
};

// An open matches.h5. Throws InputError naming the file: missing, not HDF5 or corrupt.
class HlocMatchesFile {
 public:
  explicit HlocMatchesFile(const std::filesystem::path& path);
  ~HlocMatchesFile();
  HlocMatchesFile(const HlocMatchesFile&) = delete;
  HlocMatchesFile& operator=(const HlocMatchesFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // The pair's matches, given the keypoint counts of name0 and name1. Throws InputError naming
  // the file and the pair: no group in any of hloc's forms, no `matches0`, a length other than
  // the first stored image's keypoint count, an index out of range, scores of another length.
  HlocMatches matches(const std::string& name0, const std::string& name1, size_t keypoints0,
                      size_t keypoints1) const;

 private:
  std::filesystem::path path_;
  int64_t file_ = -1;  // hid_t
};

}  // namespace semloc
