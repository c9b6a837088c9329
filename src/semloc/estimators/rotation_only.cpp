#include "semloc/estimators/rotation_only.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

#include "semloc/util/random.h"

namespace semloc {

Eigen::Matrix3d alignBearings(const std::vector<Eigen::Vector3d>& b0,
                              const std::vector<Eigen::Vector3d>& b1) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < b0.size(); ++i) H += b1[i] * b0[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

namespace {

int scoreRotation(const Eigen::Matrix3d& R, const std::vector<Eigen::Vector2d>& x0,
                  const std::vector<Eigen::Vector2d>& x1, double threshold,
                  std::vector<char>& inliers) {
  inliers.assign(x0.size(), 0);
  int n = 0;
  for (size_t i = 0; i < x0.size(); ++i) {
    const Eigen::Vector3d p = R * x0[i].homogeneous();
    if (p.z() <= 0) continue;
    inliers[i] = (p.hnormalized() - x1[i]).norm() < threshold;
    n += inliers[i];
  }
  return n;
}

}  // namespace

RotationEstimate estimateRotationOnly(const std::vector<Eigen::Vector2d>& x0,
                                      const std::vector<Eigen::Vector2d>& x1, double threshold,
                                      int max_iterations, uint64_t seed) {
  RotationEstimate best;
  const size_t n = x0.size();
  if (n < 2 || x1.size() != n) return best;
  std::vector<Eigen::Vector3d> b0(n), b1(n);
  for (size_t i = 0; i < n; ++i) {
    b0[i] = x0[i].homogeneous().normalized();
    b1[i] = x1[i].homogeneous().normalized();
  }
  Random rng(seed);  // semloc's own draw: the same samples with every standard library
  std::vector<char> inl;
  for (int it = 0; it < max_iterations; ++it) {
    const size_t i = rng.uniformIndex(n);
    const size_t j = rng.uniformIndex(n);
    if (i == j || b0[i].cross(b0[j]).norm() < 1e-6) continue;
    const Eigen::Matrix3d R = alignBearings({b0[i], b0[j]}, {b1[i], b1[j]});
    const int score = scoreRotation(R, x0, x1, threshold, inl);
    if (score > best.num_inliers) {
      best.num_inliers = score;
      best.R = R;
      best.inliers = inl;
      // Stop once the chance of a better 2-point sample is negligible (confidence 0.99999).
      const double w = static_cast<double>(score) / n;
      const double needed = std::log(1e-5) / std::log(std::max(1e-12, 1 - w * w));
      if (it > needed) break;
    }
  }
  if (best.num_inliers < 2) return best;
  for (int round = 0; round < 2; ++round) {
    std::vector<Eigen::Vector3d> in0, in1;
    for (size_t i = 0; i < n; ++i)
      if (best.inliers[i]) {
        in0.push_back(b0[i]);
        in1.push_back(b1[i]);
      }
    const Eigen::Matrix3d R = alignBearings(in0, in1);
    const int score = scoreRotation(R, x0, x1, threshold, inl);
    if (score < best.num_inliers) break;
    best.R = R;
    best.num_inliers = score;
    best.inliers = inl;
  }
  best.success = true;
  return best;
}

}  // namespace semloc
