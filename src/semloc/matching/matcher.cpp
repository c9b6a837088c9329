#include "semloc/matching/matcher.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include "semloc/util/error.h"

namespace semloc {

void MatcherOptions::Check() const {
  require(ratio > 0 && ratio <= 1, "matcher: ratio must be in (0, 1]");
  require(flann_trees >= 1, "matcher: flann_trees must be >= 1");
  require(flann_checks >= 1, "matcher: flann_checks must be >= 1");
}

namespace {

std::mutex& flannMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

std::unique_ptr<cv::flann::Index> buildFloatIndex(const cv::Mat& descriptors_f32,
                                                  const MatcherOptions& options) {
  if (descriptors_f32.rows <= 64)  // tiny sets: exact search
    return std::make_unique<cv::flann::Index>(descriptors_f32, cv::flann::LinearIndexParams(),
                                              cvflann::FLANN_DIST_L2);
  std::lock_guard<std::mutex> lock(flannMutex());
  const cv::RNG saved = cv::theRNG();
  cv::theRNG() = cv::RNG(options.seed * 0x9E3779B97F4A7C15ull + 1);
  std::srand(static_cast<unsigned>(options.seed));
  auto index = std::make_unique<cv::flann::Index>(
      descriptors_f32, cv::flann::KDTreeIndexParams(options.flann_trees), cvflann::FLANN_DIST_L2);
  cv::theRNG() = saved;
  return index;
}

namespace {

// Returns, for each row of `query`, its two nearest rows of `train` (indices, distances);
// index -1 when absent.
void knn2(const cv::Mat& query, const cv::Mat& train, int norm, const MatcherOptions& o,
          cv::Mat& indices, cv::Mat& dists) {
  indices = cv::Mat(query.rows, 2, CV_32S, cv::Scalar(-1));
  dists = cv::Mat(query.rows, 2, CV_32F, cv::Scalar(std::numeric_limits<float>::max()));
  if (query.rows == 0 || train.rows == 0) return;
  const int k = std::min(2, train.rows);
  if (norm == cv::NORM_HAMMING || norm == cv::NORM_HAMMING2) {
    cv::BFMatcher bf(norm);
    std::vector<std::vector<cv::DMatch>> knn;
    bf.knnMatch(query, train, knn, k);
    for (int i = 0; i < query.rows; ++i)
      for (size_t j = 0; j < knn[i].size(); ++j) {
        indices.at<int>(i, static_cast<int>(j)) = knn[i][j].trainIdx;
        dists.at<float>(i, static_cast<int>(j)) = knn[i][j].distance;
      }
    return;
  }
  cv::Mat q, t;
  query.convertTo(q, CV_32F);
  train.convertTo(t, CV_32F);
  cv::Mat idx(query.rows, k, CV_32S), d(query.rows, k, CV_32F);
  const auto index = buildFloatIndex(t, o);
  index->knnSearch(
      q, idx, d, k,
      t.rows <= 64 ? cv::flann::SearchParams() : cv::flann::SearchParams(o.flann_checks));
  for (int i = 0; i < query.rows; ++i)
    for (int j = 0; j < k; ++j) {
      indices.at<int>(i, j) = idx.at<int>(i, j);
      dists.at<float>(i, j) = std::sqrt(std::max(0.f, d.at<float>(i, j)));  // FLANN: squared L2
    }
}

std::vector<cv::DMatch> ratioMatches(const cv::Mat& indices, const cv::Mat& dists, double ratio) {
  std::vector<cv::DMatch> out;
  for (int i = 0; i < indices.rows; ++i) {
    const int j0 = indices.at<int>(i, 0), j1 = indices.at<int>(i, 1);
    if (j0 < 0 || j1 < 0) continue;  // the ratio test needs a second neighbour
    const float d0 = dists.at<float>(i, 0), d1 = dists.at<float>(i, 1);
    if (d0 < ratio * d1) out.emplace_back(i, j0, d0);
  }
  return out;
}

}  // namespace

std::vector<cv::DMatch> matchDescriptors(const cv::Mat& d0, const cv::Mat& d1, int norm,
                                         const MatcherOptions& options) {
  options.Check();
  require(d0.empty() || d1.empty() || d0.cols == d1.cols,
          "matchDescriptors: descriptor widths differ");
  cv::Mat idx, dist;
  knn2(d0, d1, norm, options, idx, dist);
  auto matches = ratioMatches(idx, dist, options.ratio);
  if (options.mutual && !matches.empty()) {
    cv::Mat ridx, rdist;
    knn2(d1, d0, norm, options, ridx, rdist);
    std::erase_if(matches,
                  [&](const cv::DMatch& m) { return ridx.at<int>(m.trainIdx, 0) != m.queryIdx; });
  }
  return matches;
}

std::vector<cv::DMatch> matchSubsets(const cv::Mat& d0, const std::vector<int>& rows0,
                                     const cv::Mat& d1, const std::vector<int>& rows1, int norm,
                                     const MatcherOptions& options) {
  cv::Mat s0(static_cast<int>(rows0.size()), d0.cols, d0.type());
  cv::Mat s1(static_cast<int>(rows1.size()), d1.cols, d1.type());
  for (size_t i = 0; i < rows0.size(); ++i) d0.row(rows0[i]).copyTo(s0.row(static_cast<int>(i)));
  for (size_t i = 0; i < rows1.size(); ++i) d1.row(rows1[i]).copyTo(s1.row(static_cast<int>(i)));
  auto matches = matchDescriptors(s0, s1, norm, options);
  for (auto& m : matches) {
    m.queryIdx = rows0[m.queryIdx];
    m.trainIdx = rows1[m.trainIdx];
  }
  return matches;
}

}  // namespace semloc
