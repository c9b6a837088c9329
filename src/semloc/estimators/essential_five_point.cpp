#include "semloc/estimators/essential_five_point.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>

namespace semloc {

namespace {

// Polynomials of degree <= 3 in (x, y, z), one coefficient per monomial, in this column order:
// the ten cubic monomials first (the leading ones, eliminated), then the ten of degree <= 2,
// which are the basis of the quotient ring for ten generic cubics in three unknowns.
struct Exponent {
  int x, y, z;
};
constexpr std::array<Exponent, 20> kMonomials = {{
    {3, 0, 0}, {2, 1, 0}, {1, 2, 0}, {0, 3, 0}, {2, 0, 1},  // x^3 x^2y xy^2 y^3 x^2z
    {1, 1, 1}, {0, 2, 1}, {1, 0, 2}, {0, 1, 2}, {0, 0, 3},  // xyz y^2z xz^2 yz^2 z^3
    {2, 0, 0}, {1, 1, 0}, {0, 2, 0}, {1, 0, 1}, {0, 1, 1},  // x^2 xy y^2 xz yz
    {0, 0, 2}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0},  // z^2 x y z 1
}};
constexpr int kCubic = 10;  // columns [0, 10): cubic; [10, 20): the basis

using Poly = Eigen::Matrix<double, 20, 1>;
using Linear = Eigen::Vector4d;  // coefficients of x, y, z, 1

constexpr int column(int x, int y, int z) {
  for (int k = 0; k < 20; ++k)
    if (kMonomials[k].x == x && kMonomials[k].y == y && kMonomials[k].z == z) return k;
  return -1;
}

// times[j][v]: the column of basis monomial j times x, y, z or 1 (v = 0..3).
struct TimesTable {
  int col[10][4];
};
constexpr TimesTable makeTimesTable() {
  constexpr int unit[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};
  TimesTable t{};
  for (int j = 0; j < 10; ++j)
    for (int v = 0; v < 4; ++v) {
      const Exponent& e = kMonomials[kCubic + j];
      t.col[j][v] = column(e.x + unit[v][0], e.y + unit[v][1], e.z + unit[v][2]);
    }
  return t;
}
constexpr TimesTable kTimes = makeTimesTable();

// p (degree <= 2) times a linear polynomial.
Poly times(const Poly& p, const Linear& l) {
  Poly out = Poly::Zero();
  for (int j = 0; j < 10; ++j) {
    const double c = p(kCubic + j);
    if (c == 0) continue;
    for (int v = 0; v < 4; ++v) out(kTimes.col[j][v]) += c * l(v);
  }
  return out;
}

Poly times(const Linear& a, const Linear& b) {
  Poly p = Poly::Zero();
  p.tail<4>() = a;  // x, y, z, 1 are the last four columns
  return times(p, b);
}

// The four vectors spanning the null space of the five epipolar constraints (rows of
// x1 (x) x0, E flattened row by row): the last four columns of Q in the QR of the 9x5 transpose.
Eigen::Matrix<double, 9, 4> epipolarNullSpace(const Eigen::Vector2d* x0,
                                              const Eigen::Vector2d* x1) {
  Eigen::Matrix<double, 9, 5> At;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d h0 = x0[i].homogeneous(), h1 = x1[i].homogeneous();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) At(3 * r + c, i) = h1(r) * h0(c);
  }
  const Eigen::HouseholderQR<Eigen::Matrix<double, 9, 5>> qr(At);
  const Eigen::Matrix<double, 9, 9> Q = qr.householderQ();
  return Q.rightCols<4>();
}

// The ten cubic constraints on (x, y, z), one row each: det(E) and the nine entries of
// (2 E E^T - trace(E E^T) I) E.
Eigen::Matrix<double, 10, 20> cubicConstraints(const Eigen::Matrix<double, 9, 4>& basis) {
  Linear e[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e[r][c] = basis.row(3 * r + c).transpose();
  Eigen::Matrix<double, 10, 20> M;
  const Poly det = times(Poly(times(e[1][1], e[2][2]) - times(e[1][2], e[2][1])), e[0][0]) -
                   times(Poly(times(e[1][0], e[2][2]) - times(e[1][2], e[2][0])), e[0][1]) +
                   times(Poly(times(e[1][0], e[2][1]) - times(e[1][1], e[2][0])), e[0][2]);
  M.row(0) = det.transpose();
  Poly EEt[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      EEt[i][j] = times(e[i][0], e[j][0]) + times(e[i][1], e[j][1]) + times(e[i][2], e[j][2]);
      EEt[j][i] = EEt[i][j];
    }
  const Poly trace = EEt[0][0] + EEt[1][1] + EEt[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Poly c = Poly::Zero();
      for (int k = 0; k < 3; ++k) {
        const Poly q = i == k ? Poly(2 * EEt[i][k] - trace) : Poly(2 * EEt[i][k]);
        c += times(q, e[k][j]);
      }
      M.row(1 + 3 * i + j) = c.transpose();
    }
  return M;
}

// Multiplication by x in the quotient ring: row j gives x * basis_j in the basis, from the
// Gauss-Jordan-reduced constraints (cubic monomial k = -R(k, :) . basis).
Eigen::Matrix<double, 10, 10> actionMatrix(const Eigen::Matrix<double, 10, 10>& R) {
  Eigen::Matrix<double, 10, 10> A = Eigen::Matrix<double, 10, 10>::Zero();
  for (int j = 0; j < 10; ++j) {
    const int col = kTimes.col[j][0];
    if (col < kCubic)
      A.row(j) = -R.row(col);
    else
      A(j, col - kCubic) = 1;
  }
  return A;
}

}  // namespace

EssentialSolutions solveEssentialFivePoint(const Eigen::Vector2d* x0, const Eigen::Vector2d* x1) {
  EssentialSolutions out;
  const Eigen::Matrix<double, 9, 4> basis = epipolarNullSpace(x0, x1);
  const Eigen::Matrix<double, 10, 20> M = cubicConstraints(basis);
  const Eigen::PartialPivLU<Eigen::Matrix<double, 10, 10>> lu(M.leftCols<10>());
  if (!(lu.rcond() > 1e-14)) return out;  // degenerate sample
  const Eigen::Matrix<double, 10, 10> R = lu.solve(M.rightCols<10>());
  if (!R.allFinite()) return out;
  const Eigen::EigenSolver<Eigen::Matrix<double, 10, 10>> es(actionMatrix(R), true);
  if (es.info() != Eigen::Success) return out;
  constexpr int kX = 6, kY = 7, kZ = 8, kOne = 9;  // places of x, y, z, 1 in the basis
  for (int k = 0; k < 10; ++k) {
    const std::complex<double> lambda = es.eigenvalues()(k);
    if (std::abs(lambda.imag()) > 1e-10 * std::max(1.0, std::abs(lambda.real()))) continue;
    const Eigen::Matrix<double, 10, 1> v = es.eigenvectors().col(k).real();
    if (std::abs(v(kOne)) < 1e-12 * v.norm()) continue;  // a solution at infinity
    const Eigen::Vector4d xyz1(v(kX) / v(kOne), v(kY) / v(kOne), v(kZ) / v(kOne), 1.0);
    const Eigen::Matrix<double, 9, 1> e = basis * xyz1;
    Eigen::Matrix3d E;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) E(r, c) = e(3 * r + c);
    const double norm = E.norm();
    if (!(norm > 0) || !E.allFinite()) continue;
    out.E[static_cast<size_t>(out.count++)] = E / norm;
  }
  return out;
}

EssentialSolutions solveEssentialFivePoint(const std::vector<Eigen::Vector2d>& x0,
                                           const std::vector<Eigen::Vector2d>& x1,
                                           const size_t* idx) {
  Eigen::Vector2d s0[5], s1[5];
  for (int k = 0; k < 5; ++k) {
    s0[k] = x0[idx[k]];
    s1[k] = x1[idx[k]];
  }
  return solveEssentialFivePoint(s0, s1);
}

}  // namespace semloc
