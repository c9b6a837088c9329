#include "semloc/evaluation/two_view_metrics.h"

#include "semloc/geometry/epipolar.h"

namespace semloc {

CorrectMatchResult correctMatches(const std::vector<Eigen::Vector2d>& x0,
                                  const std::vector<Eigen::Vector2d>& x1, const Camera& cam1,
                                  const Rigid3& T_c1_c0, const CorrectMatchOptions& options) {
  CorrectMatchResult r;
  r.correct.assign(x0.size(), 0);
  const Eigen::Matrix3d R = T_c1_c0.linear();
  const Eigen::Vector3d t = T_c1_c0.translation();
  r.rotation_only = t.norm() < options.rotation_only_baseline;
  if (r.rotation_only) {
    // Pure rotation: x1 ~ K1 R K0^-1 x0 on undistorted pixels.
    const Eigen::Matrix3d K1 = cam1.K();
    for (size_t i = 0; i < x0.size(); ++i) {
      const Eigen::Vector3d p = K1 * (R * x0[i].homogeneous());
      const Eigen::Vector2d pred = p.hnormalized();
      const Eigen::Vector2d obs = (K1 * x1[i].homogeneous()).hnormalized();
      r.correct[i] = (pred - obs).norm() < options.transfer_threshold_px && p.z() > 0;
    }
  } else {
    const Eigen::Matrix3d E = essentialFromPose(R, t.normalized());
    for (size_t i = 0; i < x0.size(); ++i)
      r.correct[i] = symmetricEpipolarSq(E, x0[i], x1[i]) < options.epipolar_threshold;
  }
  for (char c : r.correct) r.num_correct += c;
  return r;
}

RelativePoseErrors relativePoseErrors(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                      const Rigid3& T_c1_c0_gt) {
  RelativePoseErrors e;
  e.rotation_deg = rotationErrorDeg(R, T_c1_c0_gt.linear());
  e.heading_deg = headingErrorDeg(t, T_c1_c0_gt.translation(), true);
  return e;
}

}  // namespace semloc
