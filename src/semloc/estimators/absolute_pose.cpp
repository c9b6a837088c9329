#include "semloc/estimators/absolute_pose.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "semloc/estimators/ransac_bound.h"
#include "semloc/util/error.h"
#include "semloc/util/random.h"

namespace semloc {

void AbsolutePoseOptions::Check() const {
  require(inlier_px > 0, "absolute pose: inlier_px must be > 0");
  require(max_iterations > 0, "absolute pose: max_iterations must be > 0");
  require(confidence > 0 && confidence < 1, "absolute pose: confidence must be in (0, 1)");
  require(cauchy_px > 0, "absolute pose: cauchy_px must be > 0");
  require(refine_iterations >= 0, "absolute pose: refine_iterations must be >= 0");
}

double reprojectionErrorPx(const Camera& camera, const Rigid3& T_cam_world,
                           const Eigen::Vector3d& X_world, const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d Xc = T_cam_world * X_world;
  if (Xc.z() <= 1e-9) return std::numeric_limits<double>::infinity();
  return (camera.project(Xc) - pixel).norm();
}

namespace {

// Up to four poses from three correspondences (OpenCV's implementation of Gao et al.'s P3P),
// on normalised coordinates.
std::vector<Rigid3> solveP3P(const Eigen::Vector2d* x, const Eigen::Vector3d* X) {
  std::vector<cv::Point3d> obj(3);
  std::vector<cv::Point2d> img(3);
  for (int i = 0; i < 3; ++i) {
    obj[i] = {X[i].x(), X[i].y(), X[i].z()};
    img[i] = {x[i].x(), x[i].y()};
  }
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<Rigid3> out;
  try {
    cv::solveP3P(obj, img, cv::Mat::eye(3, 3, CV_64F), cv::Mat(), rvecs, tvecs, cv::SOLVEPNP_P3P);
  } catch (const cv::Exception&) {
    return out;  // degenerate sample
  }
  for (size_t k = 0; k < rvecs.size(); ++k) {
    cv::Mat Rm;
    cv::Rodrigues(rvecs[k], Rm);
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    cv::cv2eigen(Rm, R);
    cv::cv2eigen(tvecs[k], t);
    if (!R.allFinite() || !t.allFinite()) continue;
    Rigid3 T = Rigid3::Identity();
    T.linear() = R;
    T.translation() = t;
    out.push_back(T);
  }
  return out;
}

int countInliers(const Camera& camera, const Rigid3& T, const std::vector<Eigen::Vector2d>& px,
                 const std::vector<Eigen::Vector3d>& X, double thr, std::vector<char>* inliers) {
  int n = 0;
  if (inliers) inliers->assign(px.size(), 0);
  for (size_t i = 0; i < px.size(); ++i) {
    const bool in = reprojectionErrorPx(camera, T, X[i], px[i]) < thr;
    n += in;
    if (inliers) (*inliers)[i] = in;
  }
  return n;
}

struct ReprojectionCost {
  ReprojectionCost(const Eigen::Vector2d& x, const Eigen::Vector3d& X, double focal)
      : x_(x), X_(X), focal_(focal) {}
  template <typename T>
  bool operator()(const T* const aa, const T* const t, T* residual) const {
    const T p[3] = {T(X_.x()), T(X_.y()), T(X_.z())};
    T q[3];
    ceres::AngleAxisRotatePoint(aa, p, q);
    q[0] += t[0];
    q[1] += t[1];
    q[2] += t[2];
    if (q[2] <= T(1e-9)) q[2] = T(1e-9);
    residual[0] = T(focal_) * (q[0] / q[2] - T(x_.x()));
    residual[1] = T(focal_) * (q[1] / q[2] - T(x_.y()));
    return true;
  }
  Eigen::Vector2d x_;
  Eigen::Vector3d X_;
  double focal_;
};

}  // namespace

bool refineAbsolutePose(const std::vector<Eigen::Vector2d>& normalized,
                        const std::vector<Eigen::Vector3d>& points_world, double focal,
                        double cauchy_px, int iterations, Rigid3& T_cam_world) {
  if (normalized.size() < 3 || iterations == 0) return false;
  double aa[3], t[3];
  const Eigen::Matrix3d R = T_cam_world.linear();
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(R.data()), aa);
  for (int i = 0; i < 3; ++i) t[i] = T_cam_world.translation()(i);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::LossFunction* loss = new ceres::CauchyLoss(cauchy_px);
  for (size_t i = 0; i < normalized.size(); ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 3, 3>(
                                 new ReprojectionCost(normalized[i], points_world[i], focal)),
                             loss, aa, t);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) return false;
  Eigen::Matrix3d Rn;
  ceres::AngleAxisToRotationMatrix(aa, ceres::ColumnMajorAdapter3x3(Rn.data()));
  if (!Rn.allFinite()) return false;
  T_cam_world.linear() = Rn;
  T_cam_world.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return summary.final_cost <= summary.initial_cost;
}

bool refineOnInliers(const std::vector<Eigen::Vector2d>& pixels,
                     const std::vector<Eigen::Vector3d>& points_world, const Camera& camera,
                     const AbsolutePoseOptions& options, AbsolutePoseResult& result) {
  if (result.num_inliers < 4) return false;
  std::vector<Eigen::Vector2d> xn;
  std::vector<Eigen::Vector3d> Xw;
  for (size_t i = 0; i < pixels.size(); ++i)
    if (result.inliers[i]) {
      xn.push_back(camera.pixelToNormalized(pixels[i]));
      Xw.push_back(points_world[i]);
    }
  Rigid3 T = result.T_cam_world;
  if (!refineAbsolutePose(xn, Xw, camera.meanFocal(), options.cauchy_px, options.refine_iterations,
                          T))
    return false;
  std::vector<char> inl;
  const int count = countInliers(camera, T, pixels, points_world, options.inlier_px, &inl);
  if (count < result.num_inliers * 0.9) return false;  // the refined pose lost support
  result.T_cam_world = T;
  result.inliers = std::move(inl);
  result.num_inliers = count;
  return true;
}

double inlierRmsPx(const std::vector<Eigen::Vector2d>& pixels,
                   const std::vector<Eigen::Vector3d>& points_world, const Camera& camera,
                   const AbsolutePoseResult& result) {
  if (result.num_inliers == 0 || result.inliers.size() != pixels.size()) return 0;
  double sq = 0;
  for (size_t i = 0; i < pixels.size(); ++i)
    if (result.inliers[i]) {
      const double e = reprojectionErrorPx(camera, result.T_cam_world, points_world[i], pixels[i]);
      sq += e * e;
    }
  return std::sqrt(sq / result.num_inliers);
}

bool poseFromSample(const std::vector<Eigen::Vector2d>& normalized,
                    const std::vector<Eigen::Vector2d>& pixels,
                    const std::vector<Eigen::Vector3d>& points_world, const size_t idx[4],
                    const Camera& camera, double inlier_px, Rigid3& T_cam_world) {
  const Eigen::Vector2d xs[3] = {normalized[idx[0]], normalized[idx[1]], normalized[idx[2]]};
  const Eigen::Vector3d Xs[3] = {points_world[idx[0]], points_world[idx[1]], points_world[idx[2]]};
  double best_fourth = std::numeric_limits<double>::infinity();
  for (const Rigid3& T : solveP3P(xs, Xs)) {
    const double e = reprojectionErrorPx(camera, T, points_world[idx[3]], pixels[idx[3]]);
    if (e < best_fourth) {
      best_fourth = e;
      T_cam_world = T;
    }
  }
  return best_fourth < inlier_px;
}

AbsolutePoseResult estimateAbsolutePose(const std::vector<Eigen::Vector2d>& pixels,
                                        const std::vector<Eigen::Vector3d>& points_world,
                                        const Camera& camera, const AbsolutePoseOptions& options) {
  options.Check();
  require(pixels.size() == points_world.size(),
          "absolute pose: pixel and point lists differ in size");
  AbsolutePoseResult best;
  const size_t n = pixels.size();
  best.inliers.assign(n, 0);
  if (n < 4) return best;
  std::vector<Eigen::Vector2d> normalized(n);
  for (size_t i = 0; i < n; ++i) normalized[i] = camera.pixelToNormalized(pixels[i]);

  Random rng(options.seed);
  int needed = options.max_iterations;
  for (int it = 0; it < options.max_iterations && it < needed; ++it) {
    best.iterations = it + 1;
    size_t idx[4];
    drawDistinctSample(rng, n, 4, idx);
    Rigid3 chosen;
    if (!poseFromSample(normalized, pixels, points_world, idx, camera, options.inlier_px, chosen))
      continue;
    const int count =
        countInliers(camera, chosen, pixels, points_world, options.inlier_px, nullptr);
    if (count > best.num_inliers) {
      best.num_inliers = count;
      best.T_cam_world = chosen;
      needed = ransacSamplesNeeded(static_cast<double>(count) / n, 4, options.confidence,
                                   options.max_iterations);
    }
  }
  if (best.num_inliers < 4) {
    best.num_inliers = 0;
    return best;
  }
  countInliers(camera, best.T_cam_world, pixels, points_world, options.inlier_px, &best.inliers);
  if (options.refine) refineOnInliers(pixels, points_world, camera, options, best);
  best.rms_px = inlierRmsPx(pixels, points_world, camera, best);
  best.success = best.num_inliers >= 4;
  return best;
}

}  // namespace semloc
