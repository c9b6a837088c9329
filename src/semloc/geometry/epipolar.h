#pragma once

#include <Eigen/Core>

namespace semloc {

// Squared symmetric epipolar distance of a correspondence in normalised coordinates, as the
// paper's reference (SuperGlue) evaluation computes it:
//   d = (x1' E x0)^2 (1 / ((E x0)_1^2 + (E x0)_2^2) + 1 / ((E' x1)_1^2 + (E' x1)_2^2)).
double symmetricEpipolarSq(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0,
                           const Eigen::Vector2d& x1);

}  // namespace semloc
