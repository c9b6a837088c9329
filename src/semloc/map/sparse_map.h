#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/features/extractor.h"
#include "semloc/geometry/pose.h"
#include "semloc/retrieval/vocab_tree.h"
#include "semloc/semantic/classes.h"
#include "semloc/semantic/labels.h"

namespace semloc {

// One keyframe of the map.
struct MapFrame {
  std::string name;  // image key as listed (e.g. "gray/1561133532.png")
  int64_t timestamp_ns = 0;
  Rigid3 T_world_cam = Rigid3::Identity();  // camera-to-world
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;           // one row per keypoint (CV_32F float / CV_8U binary)
  std::vector<LabelSet> labels;  // per keypoint: classes of the boxes containing it
  std::vector<int> landmark;     // per keypoint: landmark index, -1 none

  size_t size() const { return keypoints.size(); }
  // Bytes per descriptor row.
  int descriptorBytes() const {
    return static_cast<int>(descriptors.cols * descriptors.elemSize());
  }
};

struct Observation {
  int frame = 0;
  int keypoint = 0;
  bool operator==(const Observation&) const = default;
};

struct Landmark {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world frame, metres
  int class_id = -1;                                   // majority class, -1 none
  float vote_share = 0;          // fraction of observations voting for class_id
  float reprojection_error = 0;  // mean over observations, pixels
  std::vector<Observation> observations;
};

// A sparse map: keyframes with keypoints, descriptors, labels and their landmarks; triangulated
// landmarks with class and vote share; a vocabulary tree and its retrieval database over the
// frames (saved and loaded by map_file.h, pruned and summarised by map_ops.h). Once built or
// loaded it is read-only: every const member is safe to call from many
// threads at once.
class SparseMap {
 public:
  Camera camera;               // the camera of the keypoints (pixels of the map's images)
  ExtractorOptions extractor;  // settings the keypoints were extracted with
  int descriptor_norm = cv::NORM_L2;
  ClassSet classes = ClassSet::defaultIss();
  std::vector<MapFrame> frames;
  std::vector<Landmark> landmarks;
  VocabularyTree vocabulary;
  RetrievalDatabase database;  // one BoW vector per frame, same order as frames
  std::string keep = "all";    // "all" | "static"
  nlohmann::json build = nlohmann::json::object();  // build settings and statistics

  bool binaryDescriptors() const {
    return descriptor_norm == cv::NORM_HAMMING || descriptor_norm == cv::NORM_HAMMING2;
  }
  size_t numObservations() const;
  // Top-k frames for a query image's descriptors (the vocabulary's transform + database).
  std::vector<RetrievalResult> queryFrames(const cv::Mat& descriptors, int k) const;
  // The same with a weight per descriptor row (VocabularyTree::transform); empty = unweighted.
  std::vector<RetrievalResult> queryFrames(const cv::Mat& descriptors,
                                           const std::vector<float>& weights, int k) const;
  // Recomputes the retrieval database from the frames' descriptors with the vocabulary.
  void rebuildDatabase();
  // Landmark counts per class id (-1 = none).
  std::map<int, size_t> landmarksPerClass() const;
  // Approximate resident bytes of the in-memory map (keypoints, descriptors, labels, landmarks,
  // vocabulary, database).
  size_t memoryBytes() const;
  // Throws InputError naming `source` unless every index, size and number is consistent.
  void validate(const std::string& source) const;
};

// Localizing with other extractor settings than the map's is refused: throws OptionError
// naming both settings unless they are equal or `force` is set.
void requireMapExtractor(const SparseMap& map, const ExtractorOptions& options, bool force = false);

}  // namespace semloc
