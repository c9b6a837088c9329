#include "semloc/estimators/essential_ransac.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "semloc/estimators/essential_five_point.h"
#include "semloc/estimators/ransac_bound.h"
#include "semloc/util/error.h"
#include "semloc/util/random.h"

namespace semloc {

bool isSampsonInlier(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0, const Eigen::Vector2d& x1,
                     double threshold) {
  const Eigen::Vector3d h0 = x0.homogeneous(), h1 = x1.homogeneous();
  const Eigen::Vector3d Ex0 = E * h0, Etx1 = E.transpose() * h1;
  const double den =
      Ex0.x() * Ex0.x() + Ex0.y() * Ex0.y() + Etx1.x() * Etx1.x() + Etx1.y() * Etx1.y();
  const double num = h1.dot(Ex0);
  return num * num < threshold * threshold * den;  // false for den 0 and for NaN
}

namespace {

constexpr int kSample = 5;

// Inliers of E, or -1 as soon as even all the remaining correspondences could not lift the count
// above `to_beat`.
int countInliers(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector2d>& x0,
                 const std::vector<Eigen::Vector2d>& x1, double threshold, int to_beat) {
  const int n = static_cast<int>(x0.size());
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (count + (n - i) <= to_beat) return -1;
    count += isSampsonInlier(E, x0[static_cast<size_t>(i)], x1[static_cast<size_t>(i)], threshold);
  }
  return count > to_beat ? count : -1;
}

}  // namespace

EssentialRansacResult ransacEssential(const std::vector<Eigen::Vector2d>& x0,
                                      const std::vector<Eigen::Vector2d>& x1,
                                      const EssentialRansacOptions& options) {
  require(x0.size() == x1.size(), "essential RANSAC: correspondence lists differ in size");
  require(options.threshold > 0, "essential RANSAC: threshold must be > 0");
  require(options.confidence > 0 && options.confidence < 1,
          "essential RANSAC: confidence must be in (0, 1)");
  require(options.max_iterations > 0, "essential RANSAC: max_iterations must be > 0");
  EssentialRansacResult best;
  best.inliers.assign(x0.size(), 0);
  const size_t n = x0.size();
  if (n < kSample) return best;
  Random rng(options.seed);
  int needed = options.max_iterations;
  for (int it = 0; it < options.max_iterations && it < needed; ++it) {
    best.iterations = it + 1;
    size_t idx[kSample];
    drawDistinctSample(rng, n, kSample, idx);
    const EssentialSolutions sols = solveEssentialFivePoint(x0, x1, idx);
    for (int s = 0; s < sols.count; ++s) {
      const Eigen::Matrix3d& E = sols.E[static_cast<size_t>(s)];
      const int count =
          countInliers(E, x0, x1, options.threshold, std::max(best.num_inliers, kSample - 1));
      if (count < 0) continue;
      best.num_inliers = count;
      best.E = E;
      best.success = true;
      needed = ransacSamplesNeeded(static_cast<double>(count) / static_cast<double>(n), kSample,
                                   options.confidence, options.max_iterations);
    }
  }
  if (!best.success) return best;
  for (size_t i = 0; i < n; ++i)
    best.inliers[i] = isSampsonInlier(best.E, x0[i], x1[i], options.threshold);
  return best;
}

}  // namespace semloc
