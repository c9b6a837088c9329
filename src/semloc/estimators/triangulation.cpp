#include "semloc/estimators/triangulation.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "semloc/util/error.h"

namespace semloc {

std::optional<Eigen::Vector3d> triangulateLinear(const std::vector<Rigid3>& T_cam_world,
                                                 const std::vector<Eigen::Vector2d>& x) {
  const size_t n = T_cam_world.size();
  if (n < 2 || x.size() != n) return std::nullopt;
  Eigen::MatrixXd A(2 * n, 4);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 3, 4> P = T_cam_world[i].matrix().topRows<3>();
    A.row(2 * i) = x[i].x() * P.row(2) - P.row(0);
    A.row(2 * i + 1) = x[i].y() * P.row(2) - P.row(1);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X(3)) < 1e-12) return std::nullopt;
  const Eigen::Vector3d p = X.head<3>() / X(3);
  if (!p.allFinite()) return std::nullopt;
  return p;
}

Eigen::Vector3d refinePoint(const std::vector<Rigid3>& T_cam_world,
                            const std::vector<Eigen::Vector2d>& x, const Eigen::Vector3d& X0,
                            int iterations) {
  Eigen::Vector3d X = X0;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < T_cam_world.size(); ++i) {
      const Eigen::Matrix3d R = T_cam_world[i].linear();
      const Eigen::Vector3d p = R * X + T_cam_world[i].translation();
      if (p.z() <= 1e-9) continue;
      const double iz = 1.0 / p.z();
      const Eigen::Vector2d r(p.x() * iz - x[i].x(), p.y() * iz - x[i].y());
      Eigen::Matrix<double, 2, 3> Jp;
      Jp << iz, 0, -p.x() * iz * iz, 0, iz, -p.y() * iz * iz;
      const Eigen::Matrix<double, 2, 3> J = Jp * R;
      H += J.transpose() * J;
      g += J.transpose() * r;
    }
    const Eigen::Vector3d dx = H.ldlt().solve(-g);
    if (!dx.allFinite()) break;
    X += dx;
    if (dx.norm() < 1e-10 * (1.0 + X.norm())) break;
  }
  return X;
}

double reprojectionError(const Rigid3& T_cam_world, const Eigen::Vector2d& x,
                         const Eigen::Vector3d& X) {
  const Eigen::Vector3d p = T_cam_world * X;
  if (p.z() <= 1e-9) return std::numeric_limits<double>::infinity();
  return (p.head<2>() / p.z() - x).norm();
}

double maxTriangulationAngleDeg(const std::vector<Eigen::Vector3d>& centres,
                                const Eigen::Vector3d& X) {
  double best = 0;
  for (size_t i = 0; i < centres.size(); ++i)
    for (size_t j = i + 1; j < centres.size(); ++j)
      best = std::max(best, angleBetweenDeg(X - centres[i], X - centres[j]));
  return best;
}

void BundleAdjustOptions::Check() const {
  require(loss == "none" || loss == "huber" || loss == "cauchy",
          "bundle adjustment loss must be none, huber or cauchy");
  require(loss_scale_px > 0, "bundle adjustment loss scale must be > 0");
  require(max_iterations >= 0, "bundle adjustment iterations must be >= 0");
  require(fixed_poses >= 1, "bundle adjustment needs at least one fixed pose");
}

namespace {

struct ReprojectionCost {
  ReprojectionCost(const Eigen::Vector2d& x, double f) : x_(x), f_(f) {}
  template <typename T>
  bool operator()(const T* q, const T* t, const T* X, T* r) const {
    // q: Eigen quaternion (x, y, z, w); world -> camera.
    const Eigen::Quaternion<T> Q(q[3], q[0], q[1], q[2]);
    const Eigen::Matrix<T, 3, 1> P(X[0], X[1], X[2]);
    const Eigen::Matrix<T, 3, 1> p = Q * P + Eigen::Matrix<T, 3, 1>(t[0], t[1], t[2]);
    r[0] = T(f_) * (p.x() / p.z() - T(x_.x()));
    r[1] = T(f_) * (p.y() / p.z() - T(x_.y()));
    return true;
  }
  Eigen::Vector2d x_;
  double f_;
};

double rms(const std::vector<Rigid3>& T, const std::vector<Eigen::Vector3d>& X,
           const std::vector<BundleObservation>& obs, double f) {
  if (obs.empty()) return 0;
  double s = 0;
  for (const auto& o : obs) {
    const double e = f * reprojectionError(T[o.camera], o.x, X[o.point]);
    s += std::isfinite(e) ? e * e : 1e12;
  }
  return std::sqrt(s / obs.size());
}

}  // namespace

BundleAdjustReport bundleAdjust(std::vector<Rigid3>& T_cam_world,
                                std::vector<Eigen::Vector3d>& points,
                                const std::vector<BundleObservation>& observations, double focal_px,
                                const BundleAdjustOptions& options) {
  options.Check();
  BundleAdjustReport report;
  report.initial_rms_px = rms(T_cam_world, points, observations, focal_px);
  if (observations.empty() || options.max_iterations == 0) {
    report.final_rms_px = report.initial_rms_px;
    return report;
  }
  std::vector<std::array<double, 4>> quats(T_cam_world.size());
  std::vector<std::array<double, 3>> trans(T_cam_world.size());
  for (size_t i = 0; i < T_cam_world.size(); ++i) {
    const Eigen::Quaterniond q(T_cam_world[i].linear());
    quats[i] = {q.x(), q.y(), q.z(), q.w()};
    trans[i] = {T_cam_world[i].translation().x(), T_cam_world[i].translation().y(),
                T_cam_world[i].translation().z()};
  }
  ceres::Problem::Options popts;
  popts.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(popts);
  std::vector<char> used(T_cam_world.size(), 0);
  for (const auto& o : observations) {
    ceres::LossFunction* loss = nullptr;
    if (options.loss == "huber") loss = new ceres::HuberLoss(options.loss_scale_px);
    if (options.loss == "cauchy") loss = new ceres::CauchyLoss(options.loss_scale_px);
    auto* cost = new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 4, 3, 3>(
        new ReprojectionCost(o.x, focal_px));
    problem.AddResidualBlock(cost, loss, quats[o.camera].data(), trans[o.camera].data(),
                             points[o.point].data());
    used[o.camera] = 1;
  }
  for (size_t i = 0; i < T_cam_world.size(); ++i) {
    if (!used[i]) continue;
    problem.SetManifold(quats[i].data(), new ceres::EigenQuaternionManifold);
    if (!options.refine_poses || static_cast<int>(i) < options.fixed_poses) {
      problem.SetParameterBlockConstant(quats[i].data());
      problem.SetParameterBlockConstant(trans[i].data());
    }
  }
  ceres::Solver::Options sopts;
  sopts.max_num_iterations = options.max_iterations;
  sopts.num_threads = 1;
  sopts.minimizer_progress_to_stdout = false;
  sopts.logging_type = ceres::SILENT;
  const bool sparse = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                      ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE);
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE))
    sopts.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE))
    sopts.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  if (options.refine_poses) {
    sopts.linear_solver_type = sparse ? ceres::SPARSE_SCHUR : ceres::ITERATIVE_SCHUR;
  } else {
    sopts.linear_solver_type = sparse ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::CGNR;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(sopts, &problem, &summary);
  report.iterations = static_cast<int>(summary.iterations.size());
  report.usable = summary.IsSolutionUsable();
  report.solver = ceres::LinearSolverTypeToString(sopts.linear_solver_type);
  if (options.refine_poses) {
    for (size_t i = 0; i < T_cam_world.size(); ++i) {
      const Eigen::Quaterniond q(quats[i][3], quats[i][0], quats[i][1], quats[i][2]);
      T_cam_world[i] =
          makeRigid(q.normalized(), Eigen::Vector3d(trans[i][0], trans[i][1], trans[i][2]));
    }
  }
  report.final_rms_px = rms(T_cam_world, points, observations, focal_px);
  return report;
}

}  // namespace semloc
