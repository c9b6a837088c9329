#include <gtest/gtest.h>

#include <random>

#include "semloc/estimators/essential_five_point.h"
#include "semloc/estimators/essential_ransac.h"
#include "semloc/estimators/relative_pose.h"
#include "semloc/geometry/pose.h"
#include "semloc/util/error.h"
#include "support/random_two_view.h"

namespace semloc {
namespace {

struct Views {
  Eigen::Matrix3d E_true;  // unit Frobenius norm
  std::vector<Eigen::Vector2d> x0, x1;
};

Views randomViews(int n, uint32_t seed) {
  test::RandomTwoView s = test::randomTwoView(n, seed);
  const Eigen::Matrix3d E = essentialFromPose(s.T_c1_c0.linear(), s.T_c1_c0.translation());
  return {E.normalized(), std::move(s.x0), std::move(s.x1)};
}

// Distance between essential matrices up to sign.
double essentialDistance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return std::min((A.normalized() - B.normalized()).norm(),
                  (A.normalized() + B.normalized()).norm());
}

TEST(EssentialFivePoint, OneSolutionIsTheTrueEssentialMatrix) {
  for (uint32_t seed = 1; seed <= 200; ++seed) {
    const Views v = randomViews(5, seed);
    const EssentialSolutions s = solveEssentialFivePoint(v.x0.data(), v.x1.data());
    ASSERT_GE(s.count, 1) << seed;
    ASSERT_LE(s.count, 10) << seed;
    double best = 1e9;
    for (int k = 0; k < s.count; ++k) best = std::min(best, essentialDistance(s.E[k], v.E_true));
    EXPECT_LT(best, 1e-6) << seed;
  }
}

TEST(EssentialFivePoint, EverySolutionIsEssentialAndFitsTheFivePoints) {
  for (uint32_t seed = 1; seed <= 50; ++seed) {
    const Views v = randomViews(5, seed);
    const EssentialSolutions s = solveEssentialFivePoint(v.x0.data(), v.x1.data());
    for (int k = 0; k < s.count; ++k) {
      const Eigen::Matrix3d& E = s.E[k];
      EXPECT_NEAR(E.norm(), 1.0, 1e-12);
      for (int i = 0; i < 5; ++i)
        EXPECT_LT(std::abs(v.x1[i].homogeneous().dot(E * v.x0[i].homogeneous())), 1e-9)
            << seed << " " << k;
      // An essential matrix has two equal singular values and a zero one.
      const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(E).singularValues();
      EXPECT_NEAR(sv(0), sv(1), 1e-7) << seed << " " << k;
      EXPECT_LT(sv(2), 1e-7) << seed << " " << k;
    }
  }
}

TEST(EssentialFivePoint, DegenerateSampleGivesNoSolution) {
  // Five copies of one correspondence: the constraints have rank one.
  std::vector<Eigen::Vector2d> x0(5, Eigen::Vector2d(0.1, -0.2)),
      x1(5, Eigen::Vector2d(0.15, -0.1));
  const EssentialSolutions s = solveEssentialFivePoint(x0.data(), x1.data());
  for (int k = 0; k < s.count; ++k) EXPECT_TRUE(s.E[k].allFinite());
  EXPECT_EQ(s.count, 0);
}

TEST(EssentialRansac, FindsTheModelAmongOutliersAndRepeatsForASeed) {
  const double f = 600;
  Views v = randomViews(300, 7);
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0, 0.3 / f);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  std::vector<char> truth(v.x0.size());
  for (size_t i = 0; i < v.x0.size(); ++i) {
    v.x1[i] += Eigen::Vector2d(noise(rng), noise(rng));
    truth[i] = i % 3 != 0;
    if (!truth[i]) v.x1[i] = Eigen::Vector2d(u(rng), u(rng));  // a third outliers
  }
  const EssentialRansacOptions o{1.0 / f, 0.99999, 10000, 3};
  const EssentialRansacResult r = ransacEssential(v.x0, v.x1, o);
  ASSERT_TRUE(r.success);
  EXPECT_LT(essentialDistance(r.E, v.E_true), 0.02);
  int agree = 0;
  for (size_t i = 0; i < truth.size(); ++i) agree += r.inliers[i] == truth[i];
  EXPECT_GE(agree, 290);
  // The bound for 2/3 inliers at 0.99999 is about 84 samples, far below the cap.
  EXPECT_LT(r.iterations, 500);
  const EssentialRansacResult again = ransacEssential(v.x0, v.x1, o);
  EXPECT_EQ(again.E, r.E);
  EXPECT_EQ(again.inliers, r.inliers);
  EXPECT_EQ(again.iterations, r.iterations);
}

TEST(EssentialRansac, PureNoiseFindsFewInliersAndDrawsTheCap) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  std::vector<Eigen::Vector2d> x0, x1;
  for (int i = 0; i < 200; ++i) {
    x0.emplace_back(u(rng), u(rng));
    x1.emplace_back(u(rng), u(rng));
  }
  const EssentialRansacResult r = ransacEssential(x0, x1, {1e-4, 0.99999, 300, 1});
  EXPECT_EQ(r.iterations, 300);
  EXPECT_LT(r.num_inliers, 20);
}

TEST(EssentialRansac, RejectsBadOptions) {
  const Views v = randomViews(10, 1);
  EXPECT_THROW(ransacEssential(v.x0, v.x1, {0, 0.99, 10, 0}), OptionError);
  EXPECT_THROW(ransacEssential(v.x0, v.x1, {1e-3, 1.0, 10, 0}), OptionError);
  EXPECT_THROW(ransacEssential(v.x0, v.x1, {1e-3, 0.99, 0, 0}), OptionError);
  EXPECT_THROW(fivePointRansacFromName("usac"), OptionError);
  EXPECT_EQ(fivePointRansacFromName("opencv"), FivePointRansac::kOpenCv);
  EXPECT_STREQ(fivePointRansacName(FivePointRansac::kSemloc), "semloc");
}

// Both RANSACs find the true pose on the same noisy, contaminated data.
TEST(EssentialRansac, AgreesWithOpenCvsRansac) {
  const double f = 600;
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    Views v = randomViews(400, seed);
    std::mt19937 rng(seed + 50);
    std::normal_distribution<double> noise(0, 0.5 / f);
    std::uniform_real_distribution<double> u(-0.8, 0.8);
    for (size_t i = 0; i < v.x0.size(); ++i) {
      v.x1[i] += Eigen::Vector2d(noise(rng), noise(rng));
      if (i % 2) v.x1[i] = Eigen::Vector2d(u(rng), u(rng));
    }
    RelativePoseOptions ours, theirs;
    theirs.ransac = FivePointRansac::kOpenCv;
    const RelativePoseResult a = estimateRelativePose(v.x0, v.x1, f, ours);
    const RelativePoseResult b = estimateRelativePose(v.x0, v.x1, f, theirs);
    ASSERT_TRUE(a.success && b.success) << seed;
    EXPECT_GT(a.ransac_iterations, 0);
    EXPECT_EQ(b.ransac_iterations, 0);
    EXPECT_LT(essentialDistance(a.E, v.E_true), 0.05) << seed;
    EXPECT_LT(essentialDistance(b.E, v.E_true), 0.05) << seed;
    EXPECT_NEAR(a.num_inliers, b.num_inliers, 10) << seed;
  }
}

}  // namespace
}  // namespace semloc
