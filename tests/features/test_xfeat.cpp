// XFeat on the real ISS images (skipped without the model): homographies against SURF, the Hugin
// pair, determinism, masks and the clear errors of a bad model.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "semloc/features/surf/surf_extractor.h"
#include "semloc/features/xfeat/xfeat_extractor.h"
#include "semloc/io/image.h"
#include "semloc/matching/matcher.h"
#include "semloc/pipeline/two_view.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/cli.h"
#include "support/hugin_pair.h"
#include "support/test_paths.h"
#include "support/xfeat_model.h"

namespace semloc {
namespace {

ExtractorOptions xfeatOptions(int top_k = 0) {
  return ExtractorOptions::xfeat(top_k, test::xfeatModel().string());
}
ExtractorOptions xfeatOptionsFor(const std::filesystem::path& model) {
  return ExtractorOptions::xfeat(0, model.string());
}

// H about the image centre: rotation, scale, then a perspective term (per pixel).
cv::Mat homography(cv::Size size, double deg, double scale, double perspective) {
  const double c = std::cos(deg * CV_PI / 180) * scale, s = std::sin(deg * CV_PI / 180) * scale;
  const double cx = size.width / 2.0, cy = size.height / 2.0;
  cv::Mat T = (cv::Mat_<double>(3, 3) << 1, 0, cx, 0, 1, cy, 0, 0, 1);
  cv::Mat Ti = (cv::Mat_<double>(3, 3) << 1, 0, -cx, 0, 1, -cy, 0, 0, 1);
  cv::Mat A = (cv::Mat_<double>(3, 3) << c, -s, 0, s, c, 0, perspective, 0.5 * perspective, 1);
  return T * A * Ti;
}

// Matches of image and its warp by H within 3 px of the truth.
int correctUnderHomography(const Features& f0, const Features& f1,
                           const std::vector<cv::DMatch>& matches, const cv::Mat& H) {
  int good = 0;
  for (const auto& m : matches) {
    std::vector<cv::Point2f> src = {f0.keypoints[m.queryIdx].pt}, dst;
    cv::perspectiveTransform(src, dst, H);
    good += cv::norm(dst[0] - f1.keypoints[m.trainIdx].pt) < 3.0;
  }
  return good;
}

struct Counts {
  int xfeat = 0, surf = 0, xfeat_matches = 0, surf_matches = 0;
};

Counts homographyCounts(double deg, double scale, double perspective) {
  const XFeatExtractor xfeat(xfeatOptions(4096));
  ExtractorOptions so;
  so.name = "surf";
  so.threshold = 400;
  const SurfExtractor surf(so);
  MatcherOptions mnn = MatcherOptions::mutualNearest();
  mnn.brute_force = true;
  const MatcherOptions ratio;  // SURF's: 0.7 ratio test with Laplacian signs
  Counts c;
  for (const char* name : {"m0000182.jpg", "m0004000.jpg", "m0004033.jpg"}) {
    const cv::Mat gray = loadGray(test::issReal(name));
    const cv::Mat H = homography(gray.size(), deg, scale, perspective);
    cv::Mat warped;
    cv::warpPerspective(gray, warped, H, gray.size());
    const Features x0 = xfeat.extract(gray), x1 = xfeat.extract(warped);
    const auto xm = matchDescriptors(x0.descriptors, x1.descriptors, x0.norm, mnn);
    c.xfeat += correctUnderHomography(x0, x1, xm, H);
    c.xfeat_matches += static_cast<int>(xm.size());
    const Features s0 = surf.extract(gray), s1 = surf.extract(warped);
    const auto sm =
        matchDescriptors(s0.descriptors, laplacianSigns(s0.keypoints, "surf"), s1.descriptors,
                         laplacianSigns(s1.keypoints, "surf"), s0.norm, ratio);
    c.surf += correctUnderHomography(s0, s1, sm, H);
    c.surf_matches += static_cast<int>(sm.size());
  }
  return c;
}

TEST(XFeatReal, MildHomographyDoublesSurfsCorrectMatches) {
  SEMLOC_REQUIRE_SHARED();
  SEMLOC_REQUIRE_XFEAT();
  const Counts c = homographyCounts(10, 0.8, 1e-4);
  std::cout << "mild homography (rot 10, scale 0.8): xfeat " << c.xfeat << " / " << c.xfeat_matches
            << " within 3 px, surf " << c.surf << " / " << c.surf_matches << "\n";
  RecordProperty("xfeat_correct", c.xfeat);
  RecordProperty("surf_correct", c.surf);
  EXPECT_GT(c.surf, 0);
  EXPECT_GE(c.xfeat, 2 * c.surf);
}

// Reported only: XFeat is not rotation invariant.
TEST(XFeatReal, StrongHomographyIsReported) {
  SEMLOC_REQUIRE_SHARED();
  SEMLOC_REQUIRE_XFEAT();
  const Counts c = homographyCounts(30, 0.6, 1e-4);
  std::cout << "strong homography (rot 30, scale 0.6): xfeat " << c.xfeat << " / "
            << c.xfeat_matches << " within 3 px, surf " << c.surf << " / " << c.surf_matches
            << "\n";
  RecordProperty("xfeat_correct", c.xfeat);
  RecordProperty("surf_correct", c.surf);
  EXPECT_GE(c.xfeat + c.surf, 0);  // no bound: a measurement
}

TEST(XFeatReal, HuginPairAgreesWithTheControlPoints) {
  SEMLOC_REQUIRE_SHARED();
  SEMLOC_REQUIRE_XFEAT();
  const test::HuginPair pair = test::loadHuginPair();
  ASSERT_FALSE(pair.H.empty());
  TwoViewOptions o;
  o.extractor = xfeatOptions();
  o.matcher = MatcherOptions::mutualNearest();
  const TwoViewResult r = runTwoView(pair.a, pair.b, ClassSet::defaultIss(), o);
  const auto g = pair.agreement(r, 8.0);
  std::cout << "hugin pair: " << r.matches.size() << " matches, " << g.agree << " / " << g.inside
            << " inside the hull agree within 8 px\n";
  RecordProperty("agree_share", std::to_string(g.share()));
  ASSERT_GT(g.inside, 50);
  EXPECT_GE(g.share(), 0.90) << g.agree << " / " << g.inside;
}

bool sameFeatures(const Features& a, const Features& b) {
  if (a.size() != b.size() || a.descriptors.size() != b.descriptors.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a.keypoints[i].pt != b.keypoints[i].pt ||
        a.keypoints[i].response != b.keypoints[i].response)
      return false;
  return a.descriptors.empty() || cv::norm(a.descriptors, b.descriptors, cv::NORM_INF) == 0;
}

TEST(XFeatReal, SameOutputForOneAndTwoThreadsAndTwice) {
  SEMLOC_REQUIRE_SHARED();
  SEMLOC_REQUIRE_XFEAT();
  const cv::Mat gray = loadGray(test::issReal("m0000210.jpg"));
  const Features one = XFeatExtractor(xfeatOptions(), 1).extract(gray);
  const Features two = XFeatExtractor(xfeatOptions(), 2).extract(gray);
  const Features again = XFeatExtractor(xfeatOptions(), 2).extract(gray);
  ASSERT_GT(one.size(), 1000u);
  EXPECT_TRUE(sameFeatures(one, two));
  EXPECT_TRUE(sameFeatures(two, again));
  // Keypoints in the image's own pixels, descriptors of unit length.
  for (const auto& kp : one.keypoints) {
    EXPECT_GE(kp.pt.x, 0);
    EXPECT_LT(kp.pt.x, gray.cols);
    EXPECT_LT(kp.pt.y, gray.rows);
  }
  EXPECT_NEAR(cv::norm(one.descriptors.row(0)), 1.0, 1e-5);
}

TEST(XFeatReal, MasksSelectKeypointsAfterOrBeforeTheNetwork) {
  SEMLOC_REQUIRE_SHARED();
  SEMLOC_REQUIRE_XFEAT();
  const cv::Mat gray = loadGray(test::issReal("m0000182.jpg"));
  cv::Mat mask(gray.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(100, 100, 300, 250)).setTo(255);
  const Features after = XFeatExtractor(xfeatOptions()).extract(gray, mask);
  ExtractorOptions pre = xfeatOptions();
  pre.masked_input = true;
  const Features before = XFeatExtractor(pre).extract(gray, mask);
  ASSERT_GT(after.size(), 50u);
  ASSERT_GT(before.size(), 50u);
  EXPECT_LE(before.size(), 1024u);
  for (const Features* f : {&after, &before})
    for (const auto& kp : f->keypoints)
      EXPECT_NE(mask.at<uchar>(cvRound(kp.pt.y), cvRound(kp.pt.x)), 0) << kp.pt;
  // Same positions: the same keypoints where the network saw the same pixels, other descriptors.
  EXPECT_FALSE(sameFeatures(after, before));
}

// extractEach: one forward pass for several masks (without masked_input), the same features as
// one extract() per mask; with masked_input, one pass per mask, also the same.
TEST(XFeatReal, ExtractEachEqualsOneExtractPerMask) {
  SEMLOC_REQUIRE_SHARED();
  SEMLOC_REQUIRE_XFEAT();
  const cv::Mat gray = loadGray(test::issReal("m0004000.jpg"));
  cv::Mat left(gray.size(), CV_8UC1, cv::Scalar(0)), box = left.clone();
  left(cv::Rect(0, 0, gray.cols / 2, gray.rows)).setTo(255);
  box(cv::Rect(200, 150, 250, 200)).setTo(255);
  const std::vector<cv::Mat> masks = {cv::Mat(), left, box};
  for (const bool masked_input : {false, true}) {
    SCOPED_TRACE(masked_input ? "masked_input" : "mask after the network");
    ExtractorOptions o = xfeatOptions();
    o.masked_input = masked_input;
    const XFeatExtractor ex(o);
    const std::vector<Features> each = ex.extractEach(gray, masks);
    ASSERT_EQ(each.size(), masks.size());
    for (size_t i = 0; i < masks.size(); ++i) {
      EXPECT_GT(each[i].size(), 100u) << "mask " << i;
      EXPECT_TRUE(sameFeatures(each[i], ex.extract(gray, masks[i]))) << "mask " << i;
    }
    EXPECT_FALSE(sameFeatures(each[1], each[2]));
  }
  // The default (another extractor): extract() mask by mask.
  ExtractorOptions so;
  so.name = "surf";
  const SurfExtractor surf(so);
  const std::vector<Features> each = surf.extractEach(gray, masks);
  ASSERT_EQ(each.size(), masks.size());
  for (size_t i = 0; i < masks.size(); ++i)
    EXPECT_TRUE(sameFeatures(each[i], surf.extract(gray, masks[i]))) << "mask " << i;
}

TEST(XFeatModel, BadModelsGiveOneClearError) {
  SEMLOC_REQUIRE_XFEAT();
  const test::TempDir dir;
  const std::string bytes = readFile(test::xfeatModel());
  const auto truncated = dir / "truncated.onnx";
  writeFileAtomic(truncated, std::string_view(bytes).substr(0, bytes.size() / 3));
  for (const auto& path : {truncated, test::sharedDir() / "models" / "fastestdet_coco_352.onnx",
                           dir / "missing.onnx"}) {
    if (!std::filesystem::exists(path) && path.filename() != "missing.onnx") continue;
    try {
      XFeatExtractor ex(xfeatOptionsFor(path));
      FAIL() << "no error for " << path;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      if (path.filename() != "missing.onnx") {
        EXPECT_NE(what.find("[1,3,480,640]"), std::string::npos) << what;
      }
    }
  }
  // The CLI: exit 2 and one line naming the file.
  const auto r = test::runCli("features " + test::issReal("m0000182.jpg").string() +
                              " --features xfeat --model " + truncated.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(truncated.string()), std::string::npos) << r.output;
}

// --features xfeat from the command line: features, relpose (mutual NN by default).
TEST(XFeatCli, FeaturesAndRelposeRun) {
  SEMLOC_REQUIRE_SHARED();
  SEMLOC_REQUIRE_XFEAT();
  const test::TempDir dir;
  const std::string model = " --model " + test::xfeatModel().string();
  auto r = test::runCli("features " + test::issReal("m0000182.jpg").string() +
                        " --features xfeat --max-features 1024 --threads 2" + model);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("keypoints 1024"), std::string::npos) << r.output;
  r = test::runCli("relpose --images " + test::issReal("").string() +
                   " --pair m0000182.jpg m0000210.jpg --features xfeat --out " +
                   (dir / "rp").string() + model);
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string csv = readFile(dir / "rp" / "pairs.csv");
  EXPECT_NE(csv.find("m0000182.jpg"), std::string::npos) << csv;
  r = test::runCli("eval --learned --estimate a --groundtruth b");
  EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace
}  // namespace semloc
