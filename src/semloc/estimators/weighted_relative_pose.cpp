#include "semloc/estimators/weighted_relative_pose.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "semloc/estimators/essential_five_point.h"
#include "semloc/estimators/ransac_bound.h"
#include "semloc/estimators/weighted_absolute_pose.h"
#include "semloc/util/error.h"
#include "semloc/util/random.h"

namespace semloc {

namespace {

constexpr int kSample = 5;

struct Hypothesis {
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
  double score = 0;
  int inliers = 0;
};

// Every essential matrix of OpenCV's five-point solver for one sample of five (with exactly five
// correspondences findEssentialMat returns all of its solutions, stacked).
std::vector<Eigen::Matrix3d> openCvFivePoint(const std::vector<Eigen::Vector2d>& x0,
                                             const std::vector<Eigen::Vector2d>& x1,
                                             const size_t* idx, double thr) {
  std::vector<cv::Point2d> p0(kSample), p1(kSample);
  for (int k = 0; k < kSample; ++k) {
    p0[k] = {x0[idx[k]].x(), x0[idx[k]].y()};
    p1[k] = {x1[idx[k]].x(), x1[idx[k]].y()};
  }
  cv::Mat E;
  try {
    E = cv::findEssentialMat(p0, p1, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC, 0.99, thr);
  } catch (const cv::Exception&) {
    return {};  // a degenerate sample
  }
  std::vector<Eigen::Matrix3d> out;
  for (int r = 0; r + 3 <= E.rows; r += 3) {
    Eigen::Matrix3d e;
    cv::cv2eigen(E.rowRange(r, r + 3), e);
    if (e.allFinite()) out.push_back(e);
  }
  return out;
}

// Every essential matrix of one sample of five: semloc's solver or OpenCV's (options.ransac).
std::vector<Eigen::Matrix3d> fivePointSolutions(const std::vector<Eigen::Vector2d>& x0,
                                                const std::vector<Eigen::Vector2d>& x1,
                                                const size_t* idx, double thr,
                                                FivePointRansac solver) {
  if (solver == FivePointRansac::kOpenCv) return openCvFivePoint(x0, x1, idx, thr);
  const EssentialSolutions sols = solveEssentialFivePoint(x0, x1, idx);
  return {sols.E.begin(), sols.E.begin() + sols.count};
}

// The correspondences in trust order, and the weight still to come after each position (for
// scoring's early exit).
struct TrustOrder {
  std::vector<size_t> order;
  std::vector<double> rest;  // rest[k] = sum of the weights of order[k..]
};

TrustOrder trustOrderWithRest(const std::vector<double>& weights) {
  TrustOrder t{trustOrder(weights), std::vector<double>(weights.size() + 1, 0.0)};
  for (size_t k = weights.size(); k-- > 0;) t.rest[k] = t.rest[k + 1] + weights[t.order[k]];
  return t;
}

// The weighted score of E, the correspondences visited in trust order. It stops (score
// incomplete, inliers -1) once even every remaining correspondence could not lift it to
// `to_beat`: such a hypothesis can neither win nor tie, so the result is the full scoring's.
Hypothesis scoreEssential(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector2d>& x0,
                          const std::vector<Eigen::Vector2d>& x1,
                          const std::vector<double>& weights, const TrustOrder& trust, double thr,
                          double to_beat) {
  Hypothesis h;
  h.E = E;
  for (size_t k = 0; k < trust.order.size(); ++k) {
    if (h.score + trust.rest[k] < to_beat) {
      h.inliers = -1;
      return h;
    }
    const size_t i = trust.order[k];
    if (!(sampsonError(E, x0[i], x1[i]) < thr)) continue;
    h.score += weights[i];
    ++h.inliers;
  }
  return h;
}

std::vector<char> inlierMask(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector2d>& x0,
                             const std::vector<Eigen::Vector2d>& x1, double thr) {
  std::vector<char> inl(x0.size());
  for (size_t i = 0; i < x0.size(); ++i) inl[i] = sampsonError(E, x0[i], x1[i]) < thr;
  return inl;
}

// The ordered-sampling loop: the best-scored essential matrix (inliers 0 when none).
Hypothesis weightedRansac(const std::vector<Eigen::Vector2d>& x0,
                          const std::vector<Eigen::Vector2d>& x1,
                          const std::vector<double>& weights, double thr,
                          const RelativePoseOptions& options) {
  const int n = static_cast<int>(x0.size());
  const TrustOrder trust = trustOrderWithRest(weights);
  const std::vector<size_t>& order = trust.order;
  const std::vector<int> schedule = prosacSchedule(n, kSample, options.max_iterations);
  Random rng(options.seed);
  Hypothesis best;
  int needed = options.max_iterations;
  for (int t = 1; t <= options.max_iterations && t <= needed; ++t) {
    size_t idx[kSample];
    drawProsacSample(rng, order, schedule, t, kSample, idx);
    for (const Eigen::Matrix3d& E : fivePointSolutions(x0, x1, idx, thr, options.ransac)) {
      const Hypothesis h = scoreEssential(E, x0, x1, weights, trust, thr, best.score);
      if (h.inliers < 0) continue;
      if (h.score > best.score || (h.score == best.score && h.inliers > best.inliers)) {
        best = h;
        // Plain RANSAC's bound on the best hypothesis's share of inliers among all. (PROSAC's
        // maximality bound over the most trusted prefix stopped too early on clustered static
        // objects: 1 of 5 accurate pairs on CliRelpose's fixture, against 3 with this bound.)
        needed = ransacSamplesNeeded(static_cast<double>(h.inliers) / n, kSample,
                                     options.confidence, options.max_iterations);
      }
    }
  }
  return best;
}

}  // namespace

RelativePoseResult estimateRelativePoseWeighted(const std::vector<Eigen::Vector2d>& x0,
                                                const std::vector<Eigen::Vector2d>& x1,
                                                const std::vector<double>& weights,
                                                double mean_focal,
                                                const RelativePoseOptions& options) {
  options.Check();
  require(x0.size() == x1.size() && weights.size() == x0.size(),
          "weighted relative pose: correspondence and weight lists differ in size");
  require(mean_focal > 0, "relative pose: focal length must be > 0");
  for (const double w : weights)
    require(w > 0 && std::isfinite(w), "weighted relative pose: every weight must be > 0");
  if (equalWeights(weights)) return estimateRelativePose(x0, x1, mean_focal, options);
  RelativePoseResult none;
  none.inliers.assign(x0.size(), 0);
  if (static_cast<int>(x0.size()) < options.min_matches) return none;
  const double thr = options.threshold_px / mean_focal;
  const Hypothesis best = weightedRansac(x0, x1, weights, thr, options);
  if (best.inliers < options.min_matches) return none;
  return poseFromEssential(x0, x1, best.E, inlierMask(best.E, x0, x1, thr), mean_focal, options);
}

}  // namespace semloc
