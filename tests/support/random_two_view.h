#pragma once

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "semloc/geometry/pose.h"

namespace semloc::test {

struct RandomTwoView {
  Rigid3 T_c1_c0;                       // camera 0 -> camera 1
  std::vector<Eigen::Vector2d> x0, x1;  // exact normalised correspondences
};

// n random points in front of both cameras at 2-6 m, spanning about the nav_cam's field of view
// (normalised coordinates within +-1), and a random motion: a rotation of up to ~17 deg and a
// 0.5 m baseline. One draw per statement, in a fixed order, so that every compiler makes the
// same scene for a seed.
inline RandomTwoView randomTwoView(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  RandomTwoView s;
  const double az = u(rng), ay = u(rng), ax = u(rng);
  const Eigen::Vector3d axis = Eigen::Vector3d(ax, ay, az).normalized();
  const double tz = 0.3 * u(rng), ty = u(rng), tx = u(rng);
  const double angle = 0.3 * u(rng);
  s.T_c1_c0 = makeRigid(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)),
                        Eigen::Vector3d(tx, ty, tz).normalized() * 0.5);
  while (static_cast<int>(s.x0.size()) < n) {
    const double depth = 4 + 2 * u(rng);
    const double y = u(rng), x = u(rng);
    const Eigen::Vector3d X0(x * depth, y * depth, depth);
    const Eigen::Vector3d X1 = s.T_c1_c0 * X0;
    if (X1.z() < 0.5) continue;
    s.x0.push_back(X0.hnormalized());
    s.x1.push_back(X1.hnormalized());
  }
  return s;
}

}  // namespace semloc::test
