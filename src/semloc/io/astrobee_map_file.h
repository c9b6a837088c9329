#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace semloc {

// An Astrobee sparse map (`.map`, nasa/astrobee localization/sparse_mapping), as its file holds
// it: the schema is io/astrobee_map.proto, the layout a sequence of size-prefixed messages (Map,
// its frames, its landmarks, the DBoW2 vocabulary when present). Astrobee's conventions are kept
// here:
// - feature x, y: undistorted and centred at the optical axis, (fx X / Z, fy Y / Z) of the point
//   in the camera frame (camera::UNDISTORTED_C), not pixels of any image;
// - frame poses world-to-camera (x_cam = R x_world + t);
// - camera: focal length, optical offset (the principal point in the distorted image, OpenCV's
//   pixel convention: centres at integer coordinates), distorted and undistorted image sizes,
//   distortion: none, [w] (FOV) or [k1 k2 p1 p2 (k3)] (OpenCV's radial-tangential).

struct AstrobeeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;                          // distorted image
  int undistorted_width = 0, undistorted_height = 0;  // undistorted image
  std::vector<double> distortion;                     // 0, 1, 4 or 5 values
};

struct AstrobeeFrame {
  std::optional<std::string> name;
  std::vector<Eigen::Vector2d> points;  // undistorted centred (see above), one per feature
  cv::Mat descriptors;                  // CV_8U, one row of raw descriptor bytes per feature
  // Optional per-feature scale and orientation: empty when no feature has them, else one value
  // per feature (NaN where a feature has none).
  std::vector<float> scale, orientation;
  std::optional<Eigen::Matrix<double, 3, 4>> cam_t_world;  // [R | t], world-to-camera

  size_t size() const { return points.size(); }
};

struct AstrobeeMatch {
  int frame = 0;    // camera_id
  int feature = 0;  // feature_id
  bool operator==(const AstrobeeMatch&) const = default;
};

struct AstrobeeLandmark {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::vector<AstrobeeMatch> matches;
  std::optional<std::array<double, 6>> covariance;  // r00 r01 r02 r11 r12 r22
};

// The DBoW2 vocabulary and database of a BINARYDB map, as stored (nodes in the file's order).
struct AstrobeeVocabulary {
  int k = 0, l = 0, scoring_type = 0, weighting_type = 0;
  struct Node {
    int id = 0, parent = 0;
    double weight = 0;
    std::string feature;  // DBoW2's bytes of the node's descriptor
  };
  struct Word {
    int id = 0, node = 0;
  };
  struct Entry {
    int word = 0, entry = 0;
    double weight = 0;
  };
  std::vector<Node> nodes;
  std::vector<Word> words;
  int num_entries = 0;
  std::vector<Entry> inverted_index;
};

struct AstrobeeMap {
  enum VocabDb { kNone = 0, kBinaryDb = 1, kFloatDb = 2, kVocabTree = 3 };

  std::string detector;  // detector_name: SURF, ORGBRISK, TEBLID512, TEBLID256, ...
  std::optional<std::string> descriptor_name;  // legacy, unused by Astrobee
  int descriptor_depth = 0;                    // cv::Mat::depth(): CV_32F (5) SURF, CV_8U (0)
  AstrobeeCamera camera;
  std::vector<AstrobeeFrame> frames;
  std::vector<AstrobeeLandmark> landmarks;
  std::optional<int> vocab_db;  // absent: none
  std::optional<int> orgbrisk_threshold;
  int histogram_equalization = 2;                // 0 off, 1 equalizeHist, 2 unknown, 3 CLAHE
  std::optional<AstrobeeVocabulary> vocabulary;  // read when vocab_db is BINARYDB

  // Bytes of one descriptor row (0 when the map has no feature).
  int descriptorBytes() const;
};

// Reads an Astrobee map file. Throws InputError naming the file and the problem: missing file,
// not an Astrobee map (the header does not parse, misses a required field or has impossible
// counts or camera), a truncated or malformed message (named: "frame 12 of 200"), descriptors
// of different lengths, a match to a frame or feature that is not there, bytes after the last
// message.
AstrobeeMap readAstrobeeMap(const std::filesystem::path& path);

// Writes the map atomically (a temporary file and a rename) in Astrobee's layout: header,
// frames, landmarks, and the vocabulary when vocab_db is BINARYDB and one is held. Throws
// InputError when the map is inconsistent (a match out of range, descriptor rows of another
// length than the depth allows) or the file cannot be written; nothing is written then.
void writeAstrobeeMap(const std::filesystem::path& path, const AstrobeeMap& map);

}  // namespace semloc
