#include "semloc/estimators/relative_pose.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "semloc/estimators/essential_ransac.h"
#include "semloc/estimators/rotation_only.h"
#include "semloc/geometry/pose.h"
#include "semloc/util/error.h"

namespace semloc {

double sampsonError(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0,
                    const Eigen::Vector2d& x1) {
  const Eigen::Vector3d h0 = x0.homogeneous(), h1 = x1.homogeneous();
  const Eigen::Vector3d Ex0 = E * h0, Etx1 = E.transpose() * h1;
  const double den =
      Ex0.x() * Ex0.x() + Ex0.y() * Ex0.y() + Etx1.x() * Etx1.x() + Etx1.y() * Etx1.y();
  if (den <= 0) return std::numeric_limits<double>::infinity();
  return std::abs(h1.dot(Ex0)) / std::sqrt(den);
}

namespace {

// Parameters: 3 for a rotation update exp([w]) R, 2 for t moved in its tangent plane.
struct PoseUpdate {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

PoseUpdate applyUpdate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                       const Eigen::Matrix<double, 5, 1>& d) {
  Eigen::Vector3d b1 = t.unitOrthogonal();
  Eigen::Vector3d b2 = t.cross(b1).normalized();
  const Eigen::Vector3d w = d.head<3>();
  const double angle = w.norm();
  const Eigen::Matrix3d dR =
      angle > 0 ? Eigen::AngleAxisd(angle, w / angle).matrix() : Eigen::Matrix3d::Identity();
  return {dR * R, (t + d(3) * b1 + d(4) * b2).normalized()};
}

double residuals(const std::vector<Eigen::Vector2d>& x0, const std::vector<Eigen::Vector2d>& x1,
                 const Eigen::Matrix3d& R, const Eigen::Vector3d& t, Eigen::VectorXd& r) {
  const Eigen::Matrix3d E = essentialFromPose(R, t);
  r.resize(static_cast<Eigen::Index>(x0.size()));
  for (size_t i = 0; i < x0.size(); ++i) {
    const Eigen::Vector3d h0 = x0[i].homogeneous(), h1 = x1[i].homogeneous();
    const Eigen::Vector3d Ex0 = E * h0, Etx1 = E.transpose() * h1;
    const double den =
        Ex0.x() * Ex0.x() + Ex0.y() * Ex0.y() + Etx1.x() * Etx1.x() + Etx1.y() * Etx1.y();
    r(static_cast<Eigen::Index>(i)) = den > 0 ? h1.dot(Ex0) / std::sqrt(den) : 0.0;
  }
  return r.squaredNorm();
}

}  // namespace

bool refineRelativePose(const std::vector<Eigen::Vector2d>& x0,
                        const std::vector<Eigen::Vector2d>& x1, Eigen::Matrix3d& R,
                        Eigen::Vector3d& t, int iterations) {
  if (x0.size() < 6) return false;
  Eigen::VectorXd r, rp, rm;
  double cost = residuals(x0, x1, R, t, r);
  const double start = cost;
  double lambda = 1e-3;
  const Eigen::Index n = r.size();
  for (int it = 0; it < iterations; ++it) {
    Eigen::MatrixXd J(n, 5);
    const double h = 1e-7;
    for (int k = 0; k < 5; ++k) {
      Eigen::Matrix<double, 5, 1> d = Eigen::Matrix<double, 5, 1>::Zero();
      d(k) = h;
      const PoseUpdate p = applyUpdate(R, t, d);
      d(k) = -h;
      const PoseUpdate m = applyUpdate(R, t, d);
      residuals(x0, x1, p.R, p.t, rp);
      residuals(x0, x1, m.R, m.t, rm);
      J.col(k) = (rp - rm) / (2 * h);
    }
    const Eigen::Matrix<double, 5, 5> JtJ = J.transpose() * J;
    const Eigen::Matrix<double, 5, 1> g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix<double, 5, 5> A = JtJ;
      A.diagonal() *= 1 + lambda;
      const Eigen::Matrix<double, 5, 1> d = -A.ldlt().solve(g);
      const PoseUpdate u = applyUpdate(R, t, d);
      const double c = residuals(x0, x1, u.R, u.t, rp);
      if (c < cost) {
        R = u.R;
        t = u.t;
        r = rp;
        improved = cost - c > 1e-14 * cost;
        cost = c;
        lambda = std::max(1e-9, lambda / 10);
        if (!improved) it = iterations;  // converged
        improved = true;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return cost < start;
}

const char* fivePointRansacName(FivePointRansac r) {
  return r == FivePointRansac::kOpenCv ? "opencv" : "semloc";
}

FivePointRansac fivePointRansacFromName(const std::string& name) {
  if (name == "semloc") return FivePointRansac::kSemloc;
  if (name == "opencv") return FivePointRansac::kOpenCv;
  throw OptionError("five-point RANSAC '" + name + "': expected semloc or opencv");
}

void RelativePoseOptions::Check() const {
  require(threshold_px > 0, "relative pose: threshold must be > 0");
  require(confidence > 0 && confidence < 1, "relative pose: confidence must be in (0, 1)");
  require(max_iterations > 0, "relative pose: max_iterations must be > 0");
  require(min_matches >= 5, "relative pose: min_matches must be >= 5");
  require(cheirality_min_share >= 0 && cheirality_min_share <= 1,
          "relative pose: cheirality_min_share must be in [0, 1]");
  require(rotation_only_support > 0 && rotation_only_support <= 1,
          "relative pose: rotation_only_support must be in (0, 1]");
}

namespace {

// Rounds of refinement on the inliers, each re-scored with the same threshold (OpenCV's RANSAC
// scores with the squared Sampson distance against threshold^2, as here); a round that fails or
// leaves fewer than min_matches inliers ends them.
void refineRounds(const std::vector<Eigen::Vector2d>& x0, const std::vector<Eigen::Vector2d>& x1,
                  double thr, const RelativePoseOptions& options, RelativePoseResult& r) {
  for (int round = 0; round < options.refine_rounds; ++round) {
    std::vector<Eigen::Vector2d> in0, in1;
    for (size_t i = 0; i < x0.size(); ++i)
      if (r.inliers[i]) {
        in0.push_back(x0[i]);
        in1.push_back(x1[i]);
      }
    Eigen::Matrix3d R2 = r.R;
    Eigen::Vector3d t2 = r.t;
    if (!refineRelativePose(in0, in1, R2, t2)) break;
    const Eigen::Matrix3d E2 = essentialFromPose(R2, t2);
    std::vector<char> inl(x0.size());
    int count = 0;
    for (size_t i = 0; i < x0.size(); ++i) {
      inl[i] = sampsonError(E2, x0[i], x1[i]) < thr;
      count += inl[i];
    }
    if (count < options.min_matches) break;
    r.R = R2;
    r.t = t2;
    r.E = E2;
    r.inliers = std::move(inl);
    r.num_inliers = count;
  }
}

// OpenCV's findEssentialMat(RANSAC): false for degenerate input.
bool openCvEssential(const std::vector<Eigen::Vector2d>& x0, const std::vector<Eigen::Vector2d>& x1,
                     double thr, const RelativePoseOptions& options, Eigen::Matrix3d& E_best,
                     std::vector<char>& inliers) {
  std::vector<cv::Point2d> p0(x0.size()), p1(x1.size());
  for (size_t i = 0; i < x0.size(); ++i) {
    p0[i] = {x0[i].x(), x0[i].y()};
    p1[i] = {x1[i].x(), x1[i].y()};
  }
  cv::Mat mask, E;
  try {
    E = cv::findEssentialMat(p0, p1, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC, options.confidence,
                             thr, options.max_iterations, mask);
  } catch (const cv::Exception&) {
    return false;  // degenerate input
  }
  if (E.empty() || E.rows < 3) return false;
  // findEssentialMat may stack several solutions; the first is the best-scoring.
  cv::cv2eigen(E.rowRange(0, 3), E_best);
  inliers.assign(x0.size(), 0);
  for (size_t i = 0; i < x0.size(); ++i) inliers[i] = mask.at<uchar>(static_cast<int>(i)) != 0;
  return true;
}

}  // namespace

RelativePoseResult estimateRelativePose(const std::vector<Eigen::Vector2d>& x0,
                                        const std::vector<Eigen::Vector2d>& x1, double mean_focal,
                                        const RelativePoseOptions& options) {
  options.Check();
  require(x0.size() == x1.size(), "relative pose: correspondence lists differ in size");
  require(mean_focal > 0, "relative pose: focal length must be > 0");
  RelativePoseResult r;
  r.inliers.assign(x0.size(), 0);
  if (static_cast<int>(x0.size()) < options.min_matches) return r;
  const double thr = options.threshold_px / mean_focal;
  if (options.ransac == FivePointRansac::kOpenCv) {
    Eigen::Matrix3d E;
    std::vector<char> inliers;
    if (!openCvEssential(x0, x1, thr, options, E, inliers)) return r;
    return poseFromEssential(x0, x1, E, inliers, mean_focal, options);
  }
  const EssentialRansacResult e =
      ransacEssential(x0, x1, {thr, options.confidence, options.max_iterations, options.seed});
  if (!e.success) return r;
  RelativePoseResult out = poseFromEssential(x0, x1, e.E, e.inliers, mean_focal, options);
  out.ransac_iterations = e.iterations;
  return out;
}

RelativePoseResult poseFromEssential(const std::vector<Eigen::Vector2d>& x0,
                                     const std::vector<Eigen::Vector2d>& x1,
                                     const Eigen::Matrix3d& E_in, const std::vector<char>& inliers,
                                     double mean_focal, const RelativePoseOptions& options) {
  require(x0.size() == x1.size() && inliers.size() == x0.size(),
          "relative pose: correspondence and inlier lists differ in size");
  RelativePoseResult r;
  r.inliers.assign(x0.size(), 0);
  std::vector<cv::Point2d> p0(x0.size()), p1(x1.size());
  for (size_t i = 0; i < x0.size(); ++i) {
    p0[i] = {x0[i].x(), x0[i].y()};
    p1[i] = {x1[i].x(), x1[i].y()};
  }
  cv::Mat E, mask(static_cast<int>(x0.size()), 1, CV_8U);
  cv::eigen2cv(E_in, E);
  for (size_t i = 0; i < x0.size(); ++i) mask.at<uchar>(static_cast<int>(i)) = inliers[i] ? 1 : 0;
  cv::Mat R, t;
  cv::Mat pose_mask = mask.clone();
  const int good = cv::recoverPose(E, p0, p1, cv::Mat::eye(3, 3, CV_64F), R, t, pose_mask);
  const int ransac_inliers = cv::countNonZero(mask);
  if (good < options.cheirality_min_share * ransac_inliers) {
    const RotationEstimate rot =
        estimateRotationOnly(x0, x1, options.threshold_px / mean_focal, 1000, options.seed);
    if (rot.success && rot.num_inliers >= options.rotation_only_support * ransac_inliers &&
        rot.num_inliers >= options.min_matches) {
      r.success = true;
      r.rotation_only = true;
      r.R = rot.R;
      r.t.setZero();
      r.E.setZero();
      r.inliers = rot.inliers;
      r.num_inliers = rot.num_inliers;
      return r;
    }
  }
  if (good <= 0) return r;
  cv::cv2eigen(R, r.R);
  Eigen::Vector3d tv;
  cv::cv2eigen(t, tv);
  r.t = tv.normalized();
  cv::cv2eigen(E, r.E);
  for (size_t i = 0; i < x0.size(); ++i) r.inliers[i] = mask.at<uchar>(static_cast<int>(i)) != 0;
  r.num_inliers = cv::countNonZero(mask);
  refineRounds(x0, x1, options.threshold_px / mean_focal, options, r);
  r.success = r.R.allFinite() && r.t.allFinite();
  return r;
}

}  // namespace semloc
