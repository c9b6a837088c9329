#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "report/xml_check.h"
#include "semloc/report/figures.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// A camera whose optical axis (camera +z) is horizontal at heading `yaw_rad` in the world x-y
// plane, with its y axis pointing down, optionally pitched about its x axis.
Rigid3 cameraAt(double yaw_rad, double pitch_rad = 0) {
  const Eigen::Vector3d z(std::cos(yaw_rad), std::sin(yaw_rad), 0);
  const Eigen::Vector3d y(0, 0, -1);
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  Rigid3 T = Rigid3::Identity();
  T.linear() = R * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return T;
}

TEST(Figures, EmpiricalCdfCountsFailuresAsInfinite) {
  ErrorSamples s;
  s.errors = {0.3, 0.1, 0.2, 0.2, kNaN};
  s.failures = 1;
  const Cdf c = empiricalCdf(s);
  EXPECT_EQ(c.total, 6u);
  ASSERT_EQ(c.x.size(), 3u);
  EXPECT_DOUBLE_EQ(c.x[0], 0.1);
  EXPECT_DOUBLE_EQ(c.x[1], 0.2);
  EXPECT_DOUBLE_EQ(c.x[2], 0.3);
  EXPECT_DOUBLE_EQ(c.y[0], 1.0 / 6);
  EXPECT_DOUBLE_EQ(c.y[1], 3.0 / 6);  // the two equal errors collapse to the upper level
  EXPECT_DOUBLE_EQ(c.y[2], 4.0 / 6);  // never 1: two frames failed
  EXPECT_DOUBLE_EQ(cdfAt(s, 0.2), 0.5);
  EXPECT_DOUBLE_EQ(cdfAt(s, 0.05), 0.0);
  EXPECT_DOUBLE_EQ(cdfAt(s, 1e9), 4.0 / 6);
  EXPECT_TRUE(std::isnan(cdfAt(ErrorSamples{}, 1)));
  EXPECT_TRUE(empiricalCdf(ErrorSamples{}).x.empty());
}

TEST(Figures, CdfFigureHasOneCurvePerModeInModeOrder) {
  ModeErrors m;
  m["semantic"].errors = {0.01, 0.02, 0.5};
  m["baseline"].errors = {0.1, 0.4};
  m["baseline"].failures = 2;
  const std::string svg = positionErrorCdf(m);
  EXPECT_EQ(test::checkMarkup(svg), "");
  EXPECT_NE(svg.find("baseline (4 frames)"), std::string::npos);
  EXPECT_NE(svg.find("semantic (3 frames)"), std::string::npos);
  EXPECT_LT(svg.find("baseline (4 frames)"), svg.find("semantic (3 frames)"));
  EXPECT_NE(svg.find(">0.3 m<"), std::string::npos);  // the success threshold
  EXPECT_EQ(svg, positionErrorCdf(m));
  for (const std::string& s :
       {rotationErrorCdf(m), headingErrorCdf(m), relativeRotationErrorCdf(m)})
    EXPECT_EQ(test::checkMarkup(s), "");
}

TEST(Figures, YawOfTheOpticalAxisAboutWorldZ) {
  EXPECT_NEAR(cameraYawDeg(cameraAt(0)), 0, 1e-12);
  EXPECT_NEAR(cameraYawDeg(cameraAt(kPi / 2)), 90, 1e-12);
  EXPECT_NEAR(cameraYawDeg(cameraAt(0.75 * kPi)), 135, 1e-12);
  EXPECT_NEAR(cameraYawDeg(cameraAt(-0.25 * kPi)), -45, 1e-12);
  // Pitch does not change the heading.
  EXPECT_NEAR(cameraYawDeg(cameraAt(kPi / 3, 0.4)), 60, 1e-9);
  // Identity: the optical axis is the world's z (vertical): undefined.
  EXPECT_TRUE(std::isnan(cameraYawDeg(Rigid3::Identity())));
}

TEST(Figures, UnwrapKeepsYawContinuous) {
  const std::vector<double> u = unwrapDeg({170, -170, -150, kNaN, 170, -179});
  EXPECT_DOUBLE_EQ(u[0], 170);
  EXPECT_DOUBLE_EQ(u[1], 190);
  EXPECT_DOUBLE_EQ(u[2], 210);
  EXPECT_TRUE(std::isnan(u[3]));
  EXPECT_DOUBLE_EQ(u[4], 170);
  EXPECT_DOUBLE_EQ(u[5], 181);
  EXPECT_DOUBLE_EQ(wrapNear(-170, 180), 190);
  EXPECT_DOUBLE_EQ(wrapNear(10, 370), 370);

  // Two full turns: the unwrapped yaw grows to 720 deg.
  Trajectory t;
  for (int i = 0; i <= 40; ++i) t.push_back({i * 100000000ll, cameraAt(i * 4 * kPi / 40)});
  const std::vector<double> yaw = trajectoryYawDeg(t);
  for (int i = 0; i <= 40; ++i) EXPECT_NEAR(yaw[i], i * 18.0, 1e-9) << i;
}

TEST(Figures, TrajectoryFigureShowsFourPanels) {
  Trajectory gt, est;
  for (int i = 0; i < 20; ++i) {
    Rigid3 T = cameraAt(2.8 + 0.05 * i);  // crosses +-180 deg
    T.translation() = Eigen::Vector3d(0.1 * i, 0.2, -0.3);
    gt.push_back({1000000000ll + i * 200000000ll, T});
    if (i % 3 == 0) est.push_back(gt.back());
  }
  const std::string svg = trajectoryFigure(gt, est, "semantic", "td_yaw & semantic");
  EXPECT_EQ(test::checkMarkup(svg), "");
  EXPECT_NE(svg.find("td_yaw &amp; semantic"), std::string::npos);
  EXPECT_NE(svg.find("semantic (7 localized)"), std::string::npos);
  EXPECT_NE(svg.find("yaw (deg)"), std::string::npos);
  size_t panels = 0;
  for (size_t p = svg.find("<svg x="); p != std::string::npos; p = svg.find("<svg x=", p + 1))
    ++panels;
  EXPECT_EQ(panels, 4u);
  // 7 markers per panel plus the legend swatch.
  size_t circles = 0;
  for (size_t p = svg.find("<circle"); p != std::string::npos; p = svg.find("<circle", p + 1))
    ++circles;
  EXPECT_EQ(circles, 4u * 8u);
  EXPECT_EQ(test::checkMarkup(trajectoryFigure({}, est, "baseline")), "");
}

TEST(Figures, SuccessRateFromATable) {
  Table t;
  t.title = "Success rate";
  t.columns = {"baseline", "semantic"};
  t.addRow("td_yaw", {0.5, 0.9});
  t.addRow("iva_kibo_rot", {0.25, kNaN});
  const std::string svg = successRateFigure(t);
  EXPECT_EQ(test::checkMarkup(svg), "");
  EXPECT_NE(svg.find("td_yaw, semantic: 0.9"), std::string::npos);
  EXPECT_NE(svg.find("iva_kibo_rot, baseline: 0.25"), std::string::npos);
  EXPECT_NE(svg.find(">n/a<"), std::string::npos);
}

TEST(Figures, MatchFigureAddsATitleBarAndDownscales) {
  MatchFigureInput in;
  in.title = "query 3 -> map 7";
  in.query_gray = cv::Mat(240, 320, CV_8UC1, cv::Scalar(100));
  in.map_gray = cv::Mat(240, 320, CV_8UC1, cv::Scalar(150));
  in.query_keypoints = {cv::KeyPoint(10, 10, 3), cv::KeyPoint(50, 60, 3)};
  in.map_keypoints = {cv::KeyPoint(12, 11, 3), cv::KeyPoint(200, 100, 3)};
  in.matches = {cv::DMatch(0, 0, 0.f), cv::DMatch(1, 1, 0.f)};
  in.inliers = {1, 0};
  in.query_detections = {{1, 0.9f, cv::Rect2f(5, 5, 60, 60)}};
  in.max_width = 320;
  const cv::Mat out = matchFigure(in);
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.cols, 320);
  EXPECT_EQ(out.rows, 120 + 30);
  in.max_width = 0;
  EXPECT_EQ(matchFigure(in).cols, 640);
  in.inliers = {1};
  EXPECT_THROW(matchFigure(in), OptionError);
  in.inliers = {};
  in.matches.push_back(cv::DMatch(5, 0, 0.f));
  EXPECT_THROW(matchFigure(in), OptionError);
}

}  // namespace
}  // namespace semloc
