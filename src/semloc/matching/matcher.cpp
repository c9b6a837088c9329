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

MatcherOptions MatcherOptions::mutualNearest(double ratio) {
  MatcherOptions o;
  o.ratio = ratio;
  o.mutual = true;
  return o;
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

std::vector<cv::DMatch> matchDescriptors(const cv::Mat& d0, const cv::Mat& d1, int norm,
                                         const MatcherOptions& options) {
  return matchDescriptors(d0, {}, d1, {}, norm, options);
}

std::vector<cv::DMatch> matchSubsets(const cv::Mat& d0, const std::vector<int>& rows0,
                                     const cv::Mat& d1, const std::vector<int>& rows1, int norm,
                                     const MatcherOptions& options,
                                     const std::vector<int8_t>& signs0,
                                     const std::vector<int8_t>& signs1) {
  cv::Mat s0(static_cast<int>(rows0.size()), d0.cols, d0.type());
  cv::Mat s1(static_cast<int>(rows1.size()), d1.cols, d1.type());
  for (size_t i = 0; i < rows0.size(); ++i) d0.row(rows0[i]).copyTo(s0.row(static_cast<int>(i)));
  for (size_t i = 0; i < rows1.size(); ++i) d1.row(rows1[i]).copyTo(s1.row(static_cast<int>(i)));
  std::vector<int8_t> g0, g1;
  if (!signs0.empty() && !signs1.empty()) {
    for (int r : rows0) g0.push_back(signs0.at(r));
    for (int r : rows1) g1.push_back(signs1.at(r));
  }
  auto matches = matchDescriptors(s0, g0, s1, g1, norm, options);
  for (auto& m : matches) {
    m.queryIdx = rows0[m.queryIdx];
    m.trainIdx = rows1[m.trainIdx];
  }
  return matches;
}

std::vector<int8_t> laplacianSigns(const std::vector<cv::KeyPoint>& keypoints,
                                   const std::string& extractor_name) {
  std::vector<int8_t> out;
  if (extractor_name != "surf") return out;
  out.reserve(keypoints.size());
  for (const auto& kp : keypoints) out.push_back(kp.class_id < 0 ? int8_t{-1} : int8_t{1});
  return out;
}

struct FrameMatcher::Part {
  std::vector<int> rows;  // train rows of this part (original indices)
  // Their descriptors (CV_32F for float descriptors) for brute-force search; released once
  // `index` is built, which holds a copy of its own (cv::flann::Index clones its data).
  cv::Mat sub;
  std::unique_ptr<cv::flann::Index> index;  // float descriptors with >= 1 row
  int size() const { return static_cast<int>(rows.size()); }
};

FrameMatcher::FrameMatcher(const cv::Mat& train, int norm, const MatcherOptions& options,
                           std::vector<int8_t> signs)
    : train_rows_(train.rows), train_cols_(train.cols), norm_(norm), options_(options) {
  options_.Check();
  if (options_.mutual) train_ = train;  // the reverse check matches the train rows themselves
  signed_ = options_.laplacian_sign && !signs.empty();
  require(!signed_ || signs.size() == static_cast<size_t>(train.rows),
          "FrameMatcher: one Laplacian sign per descriptor row expected");
  if (signed_) signs_ = std::move(signs);
  const bool binary = norm == cv::NORM_HAMMING || norm == cv::NORM_HAMMING2;
  const int classes = signed_ ? 2 : 1;
  for (int c = 0; c < classes; ++c) {
    auto part = std::make_unique<Part>();
    for (int i = 0; i < train.rows; ++i)
      if (!signed_ || (signs_[i] > 0) == (c == 0)) part->rows.push_back(i);
    cv::Mat sub(static_cast<int>(part->rows.size()), train.cols, train.type());
    for (size_t i = 0; i < part->rows.size(); ++i)
      train.row(part->rows[i]).copyTo(sub.row(static_cast<int>(i)));
    if (binary || sub.type() == CV_32F)
      part->sub = sub;
    else
      sub.convertTo(part->sub, CV_32F);
    if (!binary && part->sub.rows > 0 && !options_.brute_force) {
      part->index = buildFloatIndex(part->sub, options_);
      part->sub.release();
    }
    parts_.push_back(std::move(part));
  }
}

FrameMatcher::~FrameMatcher() = default;

void FrameMatcher::knn(const cv::Mat& query, const std::vector<int8_t>& query_signs,
                       std::vector<cv::DMatch>* ratio_matches, std::vector<int>* best) const {
  require(!signed_ || query_signs.size() == static_cast<size_t>(query.rows),
          "FrameMatcher: the train set has Laplacian signs, the query needs one per row");
  require(query.empty() || train_rows_ == 0 || train_cols_ == 0 || query.cols == train_cols_,
          "FrameMatcher: descriptor widths differ");
  if (best) best->assign(static_cast<size_t>(query.rows), -1);
  const bool binary = norm_ == cv::NORM_HAMMING || norm_ == cv::NORM_HAMMING2;
  for (size_t c = 0; c < parts_.size(); ++c) {
    const Part& part = *parts_[c];
    std::vector<int> qrows;
    for (int i = 0; i < query.rows; ++i)
      if (!signed_ || (query_signs[i] > 0) == (c == 0)) qrows.push_back(i);
    if (qrows.empty() || part.size() == 0) continue;
    cv::Mat q(static_cast<int>(qrows.size()), query.cols, query.type());
    for (size_t i = 0; i < qrows.size(); ++i)
      query.row(qrows[i]).copyTo(q.row(static_cast<int>(i)));
    const int k = std::min(2, part.size());
    cv::Mat idx(q.rows, 2, CV_32S, cv::Scalar(-1));
    cv::Mat dist(q.rows, 2, CV_32F, cv::Scalar(std::numeric_limits<float>::max()));
    if (binary || options_.brute_force) {
      cv::BFMatcher bf(binary ? norm_ : cv::NORM_L2);
      std::vector<std::vector<cv::DMatch>> found;
      cv::Mat qm = q;
      if (!binary) q.convertTo(qm, CV_32F);
      bf.knnMatch(qm, part.sub, found, k);
      for (int i = 0; i < q.rows; ++i)
        for (size_t j = 0; j < found[i].size(); ++j) {
          idx.at<int>(i, static_cast<int>(j)) = found[i][j].trainIdx;
          dist.at<float>(i, static_cast<int>(j)) = found[i][j].distance;
        }
    } else {
      cv::Mat qf;
      q.convertTo(qf, CV_32F);
      cv::Mat fi(q.rows, k, CV_32S), fd(q.rows, k, CV_32F);
      part.index->knnSearch(qf, fi, fd, k,
                            part.size() <= 64 ? cv::flann::SearchParams()
                                              : cv::flann::SearchParams(options_.flann_checks));
      for (int i = 0; i < q.rows; ++i)
        for (int j = 0; j < k; ++j) {
          idx.at<int>(i, j) = fi.at<int>(i, j);
          dist.at<float>(i, j) = std::sqrt(std::max(0.f, fd.at<float>(i, j)));
        }
    }
    for (int i = 0; i < q.rows; ++i) {
      const int j0 = idx.at<int>(i, 0), j1 = idx.at<int>(i, 1);
      if (best && j0 >= 0) (*best)[qrows[i]] = part.rows[j0];
      if (!ratio_matches || j0 < 0 || j1 < 0) continue;
      const float d0 = dist.at<float>(i, 0), d1 = dist.at<float>(i, 1);
      if (d0 < options_.ratio * d1) ratio_matches->emplace_back(qrows[i], part.rows[j0], d0);
    }
  }
  if (ratio_matches)
    std::stable_sort(
        ratio_matches->begin(), ratio_matches->end(),
        [](const cv::DMatch& a, const cv::DMatch& b) { return a.queryIdx < b.queryIdx; });
}

std::vector<int> FrameMatcher::nearest(const cv::Mat& query,
                                       const std::vector<int8_t>& query_signs) const {
  std::vector<int> best;
  knn(query, query_signs, nullptr, &best);
  return best;
}

std::vector<cv::DMatch> FrameMatcher::match(const cv::Mat& query,
                                            const std::vector<int8_t>& query_signs,
                                            const FrameMatcher* reverse) const {
  std::vector<cv::DMatch> matches;
  knn(query, signed_ ? query_signs : std::vector<int8_t>{}, &matches, nullptr);
  if (options_.mutual && !matches.empty()) {
    require(reverse != nullptr && reverse->size() == static_cast<size_t>(query.rows),
            "FrameMatcher: mutual matching needs the query's FrameMatcher");
    const auto back = reverse->nearest(train_, signs_);
    std::erase_if(matches, [&](const cv::DMatch& m) { return back[m.trainIdx] != m.queryIdx; });
  }
  return matches;
}

std::vector<cv::DMatch> matchDescriptors(const cv::Mat& d0, const std::vector<int8_t>& signs0,
                                         const cv::Mat& d1, const std::vector<int8_t>& signs1,
                                         int norm, const MatcherOptions& options) {
  options.Check();
  require(d0.empty() || d1.empty() || d0.cols == d1.cols,
          "matchDescriptors: descriptor widths differ");
  const bool use = options.laplacian_sign && !signs0.empty() && !signs1.empty();
  require(!use || (signs0.size() == static_cast<size_t>(d0.rows) &&
                   signs1.size() == static_cast<size_t>(d1.rows)),
          "matchDescriptors: one Laplacian sign per descriptor row expected");
  const std::vector<int8_t> none;
  const FrameMatcher train(d1, norm, options, use ? signs1 : none);
  if (!options.mutual) return train.match(d0, use ? signs0 : none);
  const FrameMatcher back(d0, norm, options, use ? signs0 : none);
  return train.match(d0, use ? signs0 : none, &back);
}

}  // namespace semloc
