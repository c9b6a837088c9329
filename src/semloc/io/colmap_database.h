#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "semloc/io/colmap_model.h"

namespace semloc {

// COLMAP's database (SQLite, COLMAP 3.x schema), read with the SQLite C API (Debian's
// libsqlite3-dev; without it semloc builds with SEMLOC_HAVE_SQLITE3=0 and the reader throws an
// InputError saying what to install). Only the tables `images`, `keypoints` and `descriptors`
// are read: keypoints are float32 rows of 2 (x y), 4 (x y scale orientation) or 6 (x y a11 a12
// a21 a22) columns in COLMAP's pixel convention ((0, 0) the top-left corner of the top-left
// pixel, so semloc's position is x - 0.5, y - 0.5); descriptors are uint8 rows (SIFT: 128).
// The row index of a keypoint is COLMAP's point2D index in the model's images.

bool colmapDatabaseSupport();

struct ColmapDbImage {
  uint32_t image_id = 0, camera_id = 0;
  std::string name;
  cv::Mat keypoints;    // N x C, CV_32F, as stored (COLMAP's convention)
  cv::Mat descriptors;  // N x D, CV_8U; empty when the image has no descriptors
};

// Every image of the database by name. Throws InputError naming the file: missing, not SQLite,
// no COLMAP tables, a blob whose size is not rows x cols x element size, keypoints with other
// than 2, 4 or 6 columns, descriptors of another count than the keypoints.
std::map<std::string, ColmapDbImage> readColmapDatabase(const std::filesystem::path& path);

// How COLMAP normalised its SIFT descriptors before storing them as uint8 (512 x value, at most
// 255): L1-root (RootSIFT, COLMAP's default, SiftExtraction.normalization = L1_ROOT) or L2.
enum class ColmapSiftNormalization { kL1Root, kL2 };
std::string colmapSiftNormalizationName(ColmapSiftNormalization n);
ColmapSiftNormalization colmapSiftNormalizationFromName(const std::string& name);  // OptionError

// COLMAP's uint8 SIFT descriptors (N x 128) as OpenCV's SIFT writes them (CV_32F, L2-normalised
// x 512, at most 255: semloc's "sift" extractor), undoing the L1-root when given.
cv::Mat siftDescriptorsFromColmap(const cv::Mat& descriptors, ColmapSiftNormalization n);

// The inverse: OpenCV-convention SIFT (CV_32F, N x 128) as COLMAP stores it (CV_8U).
cv::Mat siftDescriptorsToColmap(const cv::Mat& descriptors, ColmapSiftNormalization n);

// The matches of two images (keypoint rows of image0, image1) for writeColmapDatabase.
struct ColmapDbMatches {
  uint32_t image0 = 0, image1 = 0;
  std::vector<std::pair<uint32_t, uint32_t>> matches;
};

// Writes a COLMAP database (3.8 schema) for `model`: its cameras, its images (ids, names, camera
// ids), each image's 2D points as its keypoints (2 columns, COLMAP's convention, as stored in
// the model), `descriptors` by image id (N x 128 CV_8U, when given), and each entry of
// `matches` both as raw matches and as verified two-view inliers (two_view_geometries, config 2
// = calibrated: what COLMAP's point_triangulator reads). Written to PATH.partial, then renamed.
// Throws InputError naming the file.
void writeColmapDatabase(const std::filesystem::path& path, const ColmapModel& model,
                         const std::map<uint32_t, cv::Mat>& descriptors,
                         const std::vector<ColmapDbMatches>& matches);

}  // namespace semloc
