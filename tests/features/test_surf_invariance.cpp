// SURF on real ISS images: invariance to known warps (repeatability and matching score) and real
// matching against the Hugin control points of m0000182/m0000210.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "semloc/features/surf/surf.h"
#include "support/test_paths.h"

namespace semloc::test {
namespace {

using surf::SurfFeature2D;
using surf::SurfOptions;

struct Detected {
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
};

Detected detect(const cv::Mat& gray, bool upright = false) {
  SurfOptions o;
  o.hessian_threshold = 400;
  o.upright = upright;
  Detected d;
  SurfFeature2D(o).detectAndCompute(gray, cv::noArray(), d.kps, d.desc);
  return d;
}

cv::Point2f apply(const cv::Matx33d& H, const cv::Point2f& p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1);
  return {static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2])};
}

struct Warp {
  cv::Mat image;
  cv::Matx33d H;  // A pixel -> B pixel (pixel centres at integers)
  double scale;   // expected size ratio B / A
};

Warp rotation(const cv::Mat& a, double degrees) {
  Warp w;
  if (degrees == 90) {
    cv::rotate(a, w.image, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (rows - 1 - y, x)
    w.H = cv::Matx33d(0, -1, a.rows - 1, 1, 0, 0, 0, 0, 1);
  } else {
    const cv::Point2f c((a.cols - 1) * 0.5f, (a.rows - 1) * 0.5f);
    const cv::Mat R = cv::getRotationMatrix2D(c, degrees, 1.0);
    cv::warpAffine(a, w.image, R, a.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    w.H = cv::Matx33d(R.at<double>(0, 0), R.at<double>(0, 1), R.at<double>(0, 2),
                      R.at<double>(1, 0), R.at<double>(1, 1), R.at<double>(1, 2), 0, 0, 1);
  }
  w.scale = 1;
  return w;
}

Warp scaling(const cv::Mat& a, double s) {
  Warp w;
  cv::resize(a, w.image, cv::Size(), s, s, s < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  const double t = 0.5 * s - 0.5;  // OpenCV's resize keeps pixel-area centres
  w.H = cv::Matx33d(s, 0, t, 0, s, t, 0, 0, 1);
  w.scale = s;
  return w;
}

Warp brightness(const cv::Mat& a) {
  Warp w;
  a.convertTo(w.image, CV_8U, 1.0, 40);  // brighter by 40 grey levels (saturating)
  w.H = cv::Matx33d::eye();
  w.scale = 1;
  return w;
}

struct Scores {
  double repeatability = 0, matching = 0;
};

Scores evaluate(const Detected& A, const Detected& B, const Warp& w, const cv::Size& bsize) {
  std::vector<int> landing;
  for (size_t k = 0; k < A.kps.size(); ++k) {
    const cv::Point2f p = apply(w.H, A.kps[k].pt);
    if (p.x >= 0 && p.y >= 0 && p.x <= bsize.width - 1 && p.y <= bsize.height - 1)
      landing.push_back(static_cast<int>(k));
  }
  int repeated = 0;
  for (int k : landing) {
    const cv::Point2f p = apply(w.H, A.kps[k].pt);
    const double expected = A.kps[k].size * w.scale;
    for (const auto& b : B.kps) {
      if (cv::norm(b.pt - p) <= 2.5 && b.size <= expected * 1.5 && b.size >= expected / 1.5) {
        ++repeated;
        break;
      }
    }
  }
  Scores s;
  s.repeatability = landing.empty() ? 0 : static_cast<double>(repeated) / landing.size();
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(A.desc, B.desc, knn, 2);
  int correct = 0;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= 0.7f * m[1].distance) continue;
    const cv::Point2f p = apply(w.H, A.kps[m[0].queryIdx].pt);
    correct += cv::norm(B.kps[m[0].trainIdx].pt - p) <= 2.5;
  }
  const size_t denom = std::min(landing.size(), B.kps.size());
  s.matching = denom ? static_cast<double>(correct) / denom : 0;
  return s;
}

const char* kImages[] = {"m0000182.jpg", "m0004025.jpg"};

struct WarpCase {
  const char* name;
  double min_repeatability, min_matching;
};

void PrintTo(const WarpCase& c, std::ostream* os) { *os << c.name; }

class SurfInvariance : public ::testing::TestWithParam<WarpCase> {};

TEST_P(SurfInvariance, RepeatabilityAndMatchingScore) {
  SEMLOC_REQUIRE_SHARED();
  const WarpCase c = GetParam();
  for (const char* name : kImages) {
    const cv::Mat a = cv::imread(issReal(name).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(a.empty()) << name;
    const std::string n = c.name;
    const Warp w = n == "rot30"      ? rotation(a, 30)
                   : n == "rot90"    ? rotation(a, 90)
                   : n == "scale0.5" ? scaling(a, 0.5)
                   : n == "scale2"   ? scaling(a, 2)
                                     : brightness(a);
    const Detected A = detect(a), B = detect(w.image);
    const Scores s = evaluate(A, B, w, w.image.size());
    std::printf("[invariance] %s %s: repeatability %.3f, matching score %.3f\n", name, c.name,
                s.repeatability, s.matching);
    EXPECT_GE(s.repeatability, c.min_repeatability) << name << " " << c.name;
    EXPECT_GE(s.matching, c.min_matching) << name << " " << c.name;
    if (n == "rot90") {
      const Detected Au = detect(a, true), Bu = detect(w.image, true);
      const Scores u = evaluate(Au, Bu, w, w.image.size());
      std::printf("[invariance] %s rot90 upright: matching score %.3f\n", name, u.matching);
      EXPECT_LT(u.matching, s.matching / 5) << name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Warps, SurfInvariance,
                         ::testing::Values(WarpCase{"rot30", 0.40, 0.20},
                                           WarpCase{"rot90", 0.85, 0.75},
                                           WarpCase{"scale0.5", 0.38, 0.55},
                                           WarpCase{"scale2", 0.50, 0.40},
                                           WarpCase{"brightness", 0.80, 0.60}),
                         [](const ::testing::TestParamInfo<WarpCase>& p) {
                           std::string s = p.param.name;
                           std::replace(s.begin(), s.end(), '.', '_');
                           return s;
                         });

// Control points "c n0 N1 xA yA XB YB" of a Hugin project.
void readControlPoints(const std::filesystem::path& path, std::vector<cv::Point2f>* a,
                       std::vector<cv::Point2f>* b) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("c ", 0) != 0) continue;
    std::istringstream ss(line);
    std::string tok;
    double x = 0, y = 0, X = 0, Y = 0;
    while (ss >> tok) {
      if (tok.size() < 2) continue;
      const double v = std::atof(tok.c_str() + 1);
      if (tok[0] == 'x') x = v;
      if (tok[0] == 'y') y = v;
      if (tok[0] == 'X') X = v;
      if (tok[0] == 'Y') Y = v;
    }
    a->emplace_back(static_cast<float>(x), static_cast<float>(y));
    b->emplace_back(static_cast<float>(X), static_cast<float>(Y));
  }
}

TEST(SurfRealMatching, AgreesWithHuginControlPoints) {
  SEMLOC_REQUIRE_SHARED();
  std::vector<cv::Point2f> ca, cb;
  readControlPoints(issReal("m0000182-m0000210.pto"), &ca, &cb);
  ASSERT_GE(ca.size(), 10u);
  const cv::Mat H = cv::findHomography(ca, cb, 0);
  ASSERT_FALSE(H.empty());
  const cv::Matx33d Hm(H);
  std::vector<cv::Point2f> hull;
  cv::convexHull(ca, hull);
  const cv::Mat a = cv::imread(issReal("m0000182.jpg").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat b = cv::imread(issReal("m0000210.jpg").string(), cv::IMREAD_GRAYSCALE);
  const Detected A = detect(a), B = detect(b);
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(A.desc, B.desc, knn, 2);
  int inside = 0, agree = 0, all = 0, agree5 = 0;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= 0.7f * m[1].distance) continue;
    const cv::Point2f pa = A.kps[m[0].queryIdx].pt;
    const double err = cv::norm(apply(Hm, pa) - B.kps[m[0].trainIdx].pt);
    ++all;
    agree5 += err <= 5;
    if (cv::pointPolygonTest(hull, pa, false) < 0) continue;
    ++inside;
    agree += err <= 8;
  }
  const double share = inside ? static_cast<double>(agree) / inside : 0;
  std::printf(
      "[real matching] ratio-0.7 matches %d, inside the control-point hull %d, within 8 px "
      "of the control-point homography %.1f%%; whole image within 5 px %.1f%%\n",
      all, inside, 100 * share, all ? 100.0 * agree5 / all : 0.0);
  EXPECT_GE(inside, 50);
  EXPECT_GE(share, 0.85);
}

}  // namespace
}  // namespace semloc::test
