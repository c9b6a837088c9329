#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/flann.hpp>
#include <string>
#include <vector>

#include "semloc/features/extractor.h"

namespace semloc {

struct MatcherOptions {
  double ratio = 0.7;     // Lowe's ratio test (the paper's "goodness ratio")
  bool mutual = false;    // keep only matches that are also best in the reverse direction
  int flann_trees = 4;    // randomised kd-trees (float descriptors)
  int flann_checks = 64;  // leaves visited per query
  uint64_t seed = 0;      // seeds the kd-tree construction: the same inputs give the same matches
  // When both sides carry Laplacian signs (SURF), only pairs of the same sign are candidates:
  // each sign class is matched separately (its own index) and the results merged.
  bool laplacian_sign = true;
  // Exact (brute-force) search for float descriptors instead of FLANN's kd-trees.
  bool brute_force = false;

  // Learned features' rule (XFeat's own): mutual nearest neighbours, no ratio test (ratio 1 keeps
  // every pair whose best is strictly closer than its second; give a ratio < 1 to add one).
  static MatcherOptions mutualNearest(double ratio = 1.0);

  void Check() const;
};

// A FLANN index over float (CV_32F) descriptors: exact search for up to 64 rows, randomised
// kd-trees above. OpenCV's FLANN shuffles points with cv::theRNG() and picks splits with rand():
// both are seeded from options.seed under one lock (the caller's cv::theRNG() is restored), so
// the same descriptors and seed give the same index and the same matches, in any thread.
std::unique_ptr<cv::flann::Index> buildFloatIndex(const cv::Mat& descriptors_f32,
                                                  const MatcherOptions& options);

// k-NN matching with the ratio test: FLANN kd-trees for float descriptors, exact Hamming for
// binary ones. queryIdx indexes d0, trainIdx indexes d1. Results are sorted by queryIdx.
std::vector<cv::DMatch> matchDescriptors(const cv::Mat& d0, const cv::Mat& d1, int norm,
                                         const MatcherOptions& options);

// The same restricted to subsets of rows (indices into d0 and d1); returned indices are the
// original row indices. signs0/signs1 (per row of d0/d1, or empty): as the signed
// matchDescriptors.
std::vector<cv::DMatch> matchSubsets(const cv::Mat& d0, const std::vector<int>& rows0,
                                     const cv::Mat& d1, const std::vector<int>& rows1, int norm,
                                     const MatcherOptions& options,
                                     const std::vector<int8_t>& signs0 = {},
                                     const std::vector<int8_t>& signs1 = {});

// The Laplacian signs (+1 / -1, one per keypoint) where the extractor keeps them with its
// keypoints (SURF: KeyPoint::class_id), else empty (no sign information).
std::vector<int8_t> laplacianSigns(const std::vector<cv::KeyPoint>& keypoints,
                                   const std::string& extractor_name);

// matchDescriptors with signs: when signs0 and signs1 are both given (one per row, +1 / -1) and
// options.laplacian_sign is set, the rows of each sign are matched only with the rows of the
// same sign (ratio test within the class); otherwise as matchDescriptors.
std::vector<cv::DMatch> matchDescriptors(const cv::Mat& d0, const std::vector<int8_t>& signs0,
                                         const cv::Mat& d1, const std::vector<int8_t>& signs1,
                                         int norm, const MatcherOptions& options);

// One train set of descriptors with its search index built once, for matching many query sets
// against it (map building: one per frame). match(query) gives what matchDescriptors(query,
// train) gives (with signs: the signed overload), without rebuilding the index. Thread-safe
// after construction.
class FrameMatcher {
 public:
  FrameMatcher(const cv::Mat& train, int norm, const MatcherOptions& options,
               std::vector<int8_t> signs = {});
  ~FrameMatcher();
  FrameMatcher(const FrameMatcher&) = delete;
  FrameMatcher& operator=(const FrameMatcher&) = delete;

  // Ratio-test matches (queryIdx: query rows, trainIdx: train rows), sorted by queryIdx.
  // options.mutual: `reverse` must be the FrameMatcher of `query` (same options).
  std::vector<cv::DMatch> match(const cv::Mat& query, const std::vector<int8_t>& query_signs = {},
                                const FrameMatcher* reverse = nullptr) const;
  size_t size() const { return static_cast<size_t>(train_rows_); }

 private:
  struct Part;
  // Nearest train row of each query row (-1 none), for the mutual check.
  std::vector<int> nearest(const cv::Mat& query, const std::vector<int8_t>& query_signs) const;
  void knn(const cv::Mat& query, const std::vector<int8_t>& query_signs,
           std::vector<cv::DMatch>* ratio_matches, std::vector<int>* best) const;

  cv::Mat train_;  // kept only for options.mutual (the parts hold their own copies)
  int train_rows_ = 0, train_cols_ = 0;
  int norm_;
  MatcherOptions options_;
  bool signed_ = false;
  std::vector<int8_t> signs_;                 // when signed_
  std::vector<std::unique_ptr<Part>> parts_;  // one (unsigned) or two (sign +1, sign -1)
};

}  // namespace semloc
