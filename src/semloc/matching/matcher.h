#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/flann.hpp>
#include <vector>

#include "semloc/features/extractor.h"

namespace semloc {

struct MatcherOptions {
  double ratio = 0.7;     // Lowe's ratio test (the paper's "goodness ratio")
  bool mutual = false;    // keep only matches that are also best in the reverse direction
  int flann_trees = 4;    // randomised kd-trees (float descriptors)
  int flann_checks = 64;  // leaves visited per query
  uint64_t seed = 0;      // seeds the kd-tree construction: the same inputs give the same matches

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
// original row indices.
std::vector<cv::DMatch> matchSubsets(const cv::Mat& d0, const std::vector<int>& rows0,
                                     const cv::Mat& d1, const std::vector<int>& rows1, int norm,
                                     const MatcherOptions& options);

}  // namespace semloc
