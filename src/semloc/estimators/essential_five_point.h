#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace semloc {

// Up to ten essential matrices (unit Frobenius norm) consistent with five correspondences.
struct EssentialSolutions {
  std::array<Eigen::Matrix3d, 10> E;
  int count = 0;
};

// The minimal five-point solver for the essential matrix (Nister 2004, in the Groebner-basis
// form of Stewenius, Engels and Nister 2006): E = x X + y Y + z Z + W over the null space of the
// five epipolar constraints x1^T E x0 = 0; the ten cubic constraints det(E) = 0 and
// 2 E E^T E - trace(E E^T) E = 0 reduced by Gauss-Jordan elimination; the real eigenvectors of
// the 10x10 action matrix of multiplication by x give the solutions. x0[i], x1[i]: normalised
// image coordinates of correspondence i (i < 5). Degenerate samples give count 0.
EssentialSolutions solveEssentialFivePoint(const Eigen::Vector2d* x0, const Eigen::Vector2d* x1);

// The same for the sample x0[idx[k]] <-> x1[idx[k]], k < 5 (a RANSAC sample).
EssentialSolutions solveEssentialFivePoint(const std::vector<Eigen::Vector2d>& x0,
                                           const std::vector<Eigen::Vector2d>& x1,
                                           const size_t* idx);

}  // namespace semloc
