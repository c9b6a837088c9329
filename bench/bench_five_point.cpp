// The five-point relative pose, semloc's against OpenCV's in the same run: one minimal solve
// (five correspondences; OpenCV's findEssentialMat on exactly five points is its solver), and
// the whole RANSAC (estimateRelativePose with --five-point semloc | opencv) on 760
// correspondences with a third, a half and four fifths of outliers, 0.3 px noise, the paper's
// settings (1 px at f = 600, confidence 0.99999, at most 10,000 samples). Counters: samples drawn
// (semloc's), inliers found.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <random>

#include "semloc/estimators/essential_five_point.h"
#include "semloc/estimators/relative_pose.h"

namespace {

using semloc::FivePointRansac;

constexpr double kFocal = 600;

struct Correspondences {
  std::vector<Eigen::Vector2d> x0, x1;
};

Correspondences views(int n, double outlier_share, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 0.3 / kFocal);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d(0.3, 1, 0.2).normalized()).matrix();
  const Eigen::Vector3d t = Eigen::Vector3d(0.5, 0.1, 0.05);
  Correspondences c;
  std::bernoulli_distribution outlier(outlier_share);
  while (static_cast<int>(c.x0.size()) < n) {
    const double depth = 4 + 2 * u(rng);
    const Eigen::Vector3d X0(0.6 * u(rng) * depth, 0.5 * u(rng) * depth, depth);
    const Eigen::Vector3d X1 = R * X0 + t;
    c.x0.push_back(X0.hnormalized());
    c.x1.push_back(
        outlier(rng) ? Eigen::Vector2d(0.6 * u(rng), 0.5 * u(rng))
                     : Eigen::Vector2d(X1.hnormalized() + Eigen::Vector2d(noise(rng), noise(rng))));
  }
  return c;
}

void BM_MinimalSolve(benchmark::State& state) {
  const bool opencv = state.range(0) == 1;
  const Correspondences c = views(5000, 0.0, 1);
  size_t k = 0, solutions = 0;
  for (auto _ : state) {
    const size_t i = 5 * (k++ % 1000);
    if (opencv) {
      std::vector<cv::Point2d> p0(5), p1(5);
      for (int j = 0; j < 5; ++j) {
        p0[j] = {c.x0[i + j].x(), c.x0[i + j].y()};
        p1[j] = {c.x1[i + j].x(), c.x1[i + j].y()};
      }
      const cv::Mat E =
          cv::findEssentialMat(p0, p1, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC, 0.99, 1e-3);
      solutions += static_cast<size_t>(E.rows / 3);
    } else {
      solutions += static_cast<size_t>(semloc::solveEssentialFivePoint(&c.x0[i], &c.x1[i]).count);
    }
  }
  state.counters["solutions"] =
      benchmark::Counter(static_cast<double>(solutions) / static_cast<double>(k));
  state.SetLabel(opencv ? "opencv" : "semloc");
}
BENCHMARK(BM_MinimalSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Ransac(benchmark::State& state) {
  const bool opencv = state.range(0) == 1;
  const double outliers = static_cast<double>(state.range(1)) / 100.0;
  const Correspondences c = views(760, outliers, 2);
  semloc::RelativePoseOptions o;
  o.ransac = opencv ? FivePointRansac::kOpenCv : FivePointRansac::kSemloc;
  semloc::RelativePoseResult r;
  for (auto _ : state) {
    r = semloc::estimateRelativePose(c.x0, c.x1, kFocal, o);
    benchmark::DoNotOptimize(r.num_inliers);
  }
  state.counters["inliers"] = r.num_inliers;
  state.counters["samples"] = r.ransac_iterations;
  state.SetLabel(std::string(opencv ? "opencv" : "semloc") + ", " + std::to_string(state.range(1)) +
                 "% outliers");
}
BENCHMARK(BM_Ransac)
    ->ArgsProduct({{0, 1}, {33, 50, 80}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
