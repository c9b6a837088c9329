#include "semloc/geometry/epipolar.h"

#include <Eigen/Geometry>
#include <limits>

namespace semloc {

double symmetricEpipolarSq(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0,
                           const Eigen::Vector2d& x1) {
  const Eigen::Vector3d h0 = x0.homogeneous(), h1 = x1.homogeneous();
  const Eigen::Vector3d Ex0 = E * h0;
  const Eigen::Vector3d Etx1 = E.transpose() * h1;
  const double num = h1.dot(Ex0);
  const double a = Ex0.x() * Ex0.x() + Ex0.y() * Ex0.y();
  const double b = Etx1.x() * Etx1.x() + Etx1.y() * Etx1.y();
  if (a <= 0 || b <= 0) return std::numeric_limits<double>::infinity();
  return num * num * (1.0 / a + 1.0 / b);
}

}  // namespace semloc
