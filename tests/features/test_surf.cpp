// SURF: descriptor sanity, masks, dynamic threshold, the extractor interface.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "semloc/features/extractor.h"
#include "semloc/features/surf/dynamic_threshold.h"
#include "semloc/features/surf/integral_image.h"
#include "semloc/features/surf/surf.h"
#include "semloc/features/surf/surf_extractor.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc::test {
namespace {

using surf::SurfFeature2D;
using surf::SurfOptions;

// A textured synthetic image (no shared data needed): blurred random blobs.
cv::Mat syntheticImage(int w = 320, int h = 240, uint64_t seed = 7) {
  cv::Mat img(h, w, CV_8U, cv::Scalar(90));
  cv::RNG rng(seed);
  for (int k = 0; k < 120; ++k) {
    const cv::Point c(rng.uniform(0, w), rng.uniform(0, h));
    cv::circle(img, c, rng.uniform(3, 18), cv::Scalar(rng.uniform(0, 255)), cv::FILLED);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.2);
  return img;
}

cv::Mat loadIss(const std::string& name) {
  return cv::imread(issReal(name).string(), cv::IMREAD_GRAYSCALE);
}

struct Out {
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
};

Out runSurf(const SurfOptions& o, const cv::Mat& gray, const cv::Mat& mask = cv::Mat()) {
  Out r;
  SurfFeature2D(o).detectAndCompute(gray, mask, r.kps, r.desc);
  return r;
}

TEST(SurfIntegral, MatchesOpenCv) {
  const cv::Mat img = syntheticImage(97, 53);
  const surf::IntegralImage ii(img);
  cv::Mat ref;
  cv::integral(img, ref, CV_32S);
  for (int y = 0; y <= img.rows; ++y)
    for (int x = 0; x <= img.cols; ++x) ASSERT_EQ(*ii.at(y, x), ref.at<int>(y, x));
  EXPECT_EQ(ii.box(3, 4, 10, 20), cv::sum(img(cv::Rect(3, 4, 7, 16)))[0]);
}

TEST(SurfDescriptor, UnitNormDimensionsAndDeterminism) {
  const cv::Mat img = syntheticImage();
  for (bool extended : {false, true}) {
    SurfOptions o;
    o.hessian_threshold = 100;
    o.extended = extended;
    const Out a = runSurf(o, img), b = runSurf(o, img);
    ASSERT_GT(a.kps.size(), 20u);
    ASSERT_EQ(a.desc.rows, static_cast<int>(a.kps.size()));
    EXPECT_EQ(a.desc.cols, extended ? 128 : 64);
    EXPECT_EQ(a.desc.type(), CV_32F);
    for (int r = 0; r < a.desc.rows; ++r) EXPECT_NEAR(cv::norm(a.desc.row(r)), 1.0, 1e-4);
    // Deterministic, bit for bit.
    ASSERT_EQ(a.kps.size(), b.kps.size());
    for (size_t k = 0; k < a.kps.size(); ++k) {
      EXPECT_EQ(a.kps[k].pt, b.kps[k].pt);
      EXPECT_EQ(a.kps[k].size, b.kps[k].size);
      EXPECT_EQ(a.kps[k].angle, b.kps[k].angle);
      EXPECT_EQ(a.kps[k].class_id, b.kps[k].class_id);
    }
    EXPECT_EQ(cv::norm(a.desc, b.desc, cv::NORM_INF), 0.0);
    for (const auto& kp : a.kps) EXPECT_TRUE(kp.class_id == 1 || kp.class_id == -1);
  }
}

TEST(SurfDescriptor, IdenticalPatchesGiveIdenticalDescriptors) {
  // The same textured tile at two places of a flat canvas: keypoints at corresponding places
  // have identical descriptors (tile offsets are multiples of 8 so that every octave's grid
  // sees the same samples).
  const cv::Mat tile = syntheticImage(120, 120, 3);
  cv::Mat canvas(240, 400, CV_8U, cv::Scalar(90));
  tile.copyTo(canvas(cv::Rect(24, 64, 120, 120)));
  tile.copyTo(canvas(cv::Rect(224, 64, 120, 120)));
  SurfOptions o;
  o.hessian_threshold = 200;
  const Out r = runSurf(o, canvas);
  int pairs = 0;
  for (size_t a = 0; a < r.kps.size(); ++a) {
    const auto& ka = r.kps[a];
    if (ka.pt.x > 200 || ka.size > 30) continue;  // small keypoints of the left tile
    if (ka.pt.x < 24 + 25 || ka.pt.x > 24 + 95 || ka.pt.y < 64 + 25 || ka.pt.y > 64 + 95) continue;
    for (size_t b = 0; b < r.kps.size(); ++b) {
      const auto& kb = r.kps[b];
      if (std::abs(kb.pt.x - ka.pt.x - 200) < 1e-3f && std::abs(kb.pt.y - ka.pt.y) < 1e-3f &&
          kb.size == ka.size) {
        EXPECT_EQ(ka.angle, kb.angle);
        EXPECT_EQ(cv::norm(r.desc.row(static_cast<int>(a)), r.desc.row(static_cast<int>(b)),
                           cv::NORM_INF),
                  0.0);
        ++pairs;
      }
    }
  }
  EXPECT_GE(pairs, 3);
}

TEST(SurfMask, NoKeypointOutsideAndInteriorEqualsUnmasked) {
  SEMLOC_REQUIRE_SHARED();
  const cv::Mat gray = loadIss("m0000182.jpg");
  ASSERT_FALSE(gray.empty());
  cv::Mat mask = cv::Mat::zeros(gray.size(), CV_8U);
  cv::circle(mask, cv::Point(300, 280), 170, cv::Scalar(255), cv::FILLED);
  cv::rectangle(mask, cv::Rect(520, 60, 200, 150), cv::Scalar(255), cv::FILLED);
  SurfOptions o;
  const Out full = runSurf(o, gray);
  const Out masked = runSurf(o, gray, mask);
  ASSERT_GT(masked.kps.size(), 100u);
  for (const auto& kp : masked.kps)
    ASSERT_NE(mask.at<uint8_t>(cvRound(kp.pt.y), cvRound(kp.pt.x)), 0) << kp.pt;
  // Interior: keypoints farther from the mask border than their own filter side (their size)
  // plus 8 px (the coarsest grid step) must be found identically with and without the mask.
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, 3);
  auto interior = [&](const cv::KeyPoint& kp) {
    return dist.at<float>(cvRound(kp.pt.y), cvRound(kp.pt.x)) > kp.size + 8;
  };
  auto key = [](const cv::KeyPoint& kp) {
    return std::make_tuple(kp.pt.x, kp.pt.y, kp.size, kp.angle, kp.response, kp.class_id);
  };
  std::map<std::tuple<float, float, float, float, float, int>, int> in_masked;
  for (size_t k = 0; k < masked.kps.size(); ++k)
    in_masked[key(masked.kps[k])] = static_cast<int>(k);
  int interior_count = 0, masked_interior = 0;
  for (size_t k = 0; k < full.kps.size(); ++k) {
    if (!interior(full.kps[k])) continue;
    ++interior_count;
    const auto it = in_masked.find(key(full.kps[k]));
    ASSERT_NE(it, in_masked.end()) << "interior keypoint missing at " << full.kps[k].pt;
    EXPECT_EQ(
        cv::norm(full.desc.row(static_cast<int>(k)), masked.desc.row(it->second), cv::NORM_INF),
        0.0);
  }
  for (const auto& kp : masked.kps) masked_interior += interior(kp);
  EXPECT_EQ(interior_count, masked_interior);
  EXPECT_GT(interior_count, 100);
}

TEST(SurfDynamic, OnePassLandsInRangeOnEveryIssImage) {
  SEMLOC_REQUIRE_SHARED();
  for (const char* name : {"m0000182.jpg", "m0000189.jpg", "m0000210.jpg", "m0004000.jpg",
                           "m0004025.jpg", "m0004033.jpg", "m0004050.jpg"}) {
    const cv::Mat gray = loadIss(name);
    ASSERT_FALSE(gray.empty()) << name;
    SurfOptions o;
    o.mode = surf::ThresholdMode::kOnePass;  // defaults 1000..5000
    SurfFeature2D f(o);
    std::vector<cv::KeyPoint> kps;
    f.detect(gray, kps);
    EXPECT_GE(kps.size(), 1000u) << name;
    EXPECT_LE(kps.size(), 5000u) << name;
    // Narrow bounds force the threshold up or down.
    o.dynamic.min_features = 2000;
    o.dynamic.max_features = 2100;
    SurfFeature2D g(o);
    g.detect(gray, kps);
    EXPECT_GE(kps.size(), 2000u) << name;
    EXPECT_LE(kps.size(), 2100u) << name;
    o.dynamic.min_features = 300;
    o.dynamic.max_features = 400;
    SurfFeature2D h(o);
    h.detect(gray, kps);
    EXPECT_GE(kps.size(), 300u) << name;
    EXPECT_LE(kps.size(), 400u) << name;
  }
}

TEST(SurfDynamic, OnePassIsStatelessAcrossThreads) {
  const cv::Mat a = syntheticImage(320, 240, 1), b = syntheticImage(320, 240, 2);
  ExtractorOptions eo;
  eo.name = "surf";
  eo.dynamic_min = 50;
  eo.dynamic_max = 80;
  const auto ex = createExtractor(eo);
  const Features ra = ex->extract(a), rb = ex->extract(b);
  Features pa, pb;
  std::thread t1([&] { pb = ex->extract(b); });
  std::thread t2([&] { pa = ex->extract(a); });
  t1.join();
  t2.join();
  ASSERT_EQ(ra.size(), pa.size());
  ASSERT_EQ(rb.size(), pb.size());
  EXPECT_EQ(cv::norm(ra.descriptors, pa.descriptors, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(rb.descriptors, pb.descriptors, cv::NORM_INF), 0.0);
  EXPECT_GE(ra.size(), 50u);
  EXPECT_LE(ra.size(), 80u);
}

TEST(SurfDynamic, SequentialFollowsTheAstrobeeSequence) {
  surf::DynamicThresholdOptions d;
  d.min_features = 1000;
  d.max_features = 5000;
  // Too few at every threshold: five detections, x0.9 each time, and the next frame starts
  // from the threshold after the fifth adjustment.
  surf::SequentialThreshold seq(d, 400);
  std::vector<double> asked;
  const double used = seq.run([&](double t) {
    asked.push_back(t);
    return size_t{10};
  });
  const std::vector<double> expect = {400, 360, 324, 291.6, 262.44};
  ASSERT_EQ(seq.thresholds().size(), expect.size());
  for (size_t k = 0; k < expect.size(); ++k) {
    EXPECT_NEAR(seq.thresholds()[k], expect[k], 1e-9);
    EXPECT_NEAR(asked[k], expect[k], 1e-9);
  }
  EXPECT_NEAR(used, 262.44, 1e-9);
  EXPECT_NEAR(seq.threshold(), 236.196, 1e-9);
  // In range at the first try: one detection, no change.
  seq.run([](double) { return size_t{3000}; });
  ASSERT_EQ(seq.thresholds().size(), 1u);
  EXPECT_NEAR(seq.threshold(), 236.196, 1e-9);
  // Too many, then in range: x1.1 once.
  int calls = 0;
  seq.run([&](double) { return ++calls == 1 ? size_t{9000} : size_t{4000}; });
  ASSERT_EQ(seq.thresholds().size(), 2u);
  EXPECT_NEAR(seq.thresholds()[1], 236.196 * 1.1, 1e-9);
  // Bounds: [1.1, 1000].
  surf::SequentialThreshold low(d, 1.2);
  low.run([](double) { return size_t{0}; });
  EXPECT_NEAR(low.thresholds()[1], 1.1, 1e-12);
  EXPECT_NEAR(low.threshold(), 1.1, 1e-12);
  surf::SequentialThreshold high(d, 950);
  high.run([](double) { return size_t{100000}; });
  EXPECT_NEAR(high.thresholds()[1], 1000, 1e-12);
  EXPECT_NEAR(high.threshold(), 1000, 1e-12);
}

TEST(SurfDynamic, SequentialOnRealImagesCarriesTheThreshold) {
  SEMLOC_REQUIRE_SHARED();
  const cv::Mat gray = loadIss("m0000182.jpg");
  SurfOptions o;
  o.mode = surf::ThresholdMode::kSequential;
  o.dynamic.min_features = 2000;  // 1471 at 400: too few
  o.dynamic.max_features = 5000;
  SurfFeature2D f(o);
  std::vector<cv::KeyPoint> kps;
  f.detect(gray, kps);
  const auto s1 = f.lastStats();
  ASSERT_FALSE(s1.thresholds.empty());
  EXPECT_DOUBLE_EQ(s1.thresholds[0], 400);
  for (size_t k = 1; k < s1.thresholds.size(); ++k)
    EXPECT_NEAR(s1.thresholds[k], s1.thresholds[k - 1] * 0.9, 1e-9);
  // The count of the kept detection is that of a fixed-threshold detection at its threshold.
  SurfOptions fixed;
  fixed.hessian_threshold = s1.threshold;
  std::vector<cv::KeyPoint> ref;
  SurfFeature2D(fixed).detect(gray, ref);
  EXPECT_EQ(kps.size(), ref.size());
  // Next frame starts where this one left off.
  f.detect(gray, kps);
  const auto s2 = f.lastStats();
  const double carried = s1.thresholds.back() * (s1.thresholds.size() == 5 ? 0.9 : 1.0);
  if (s1.thresholds.size() == 5) {
    EXPECT_NEAR(s2.thresholds[0], carried, 1e-9);
  }
  EXPECT_GE(kps.size(), 2000u);
}

TEST(SurfExtractorInterface, RegisteredAndOptionsApplied) {
  const auto names = extractorNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "surf"), names.end());
  const cv::Mat img = syntheticImage();
  ExtractorOptions eo;
  eo.name = "surf";
  eo.threshold = 100;
  eo.extended = true;
  const Features f = createExtractor(eo)->extract(img);
  EXPECT_EQ(f.descriptors.cols, 128);
  EXPECT_EQ(f.norm, cv::NORM_L2);
  EXPECT_FALSE(f.binary());
  eo.extended = false;
  eo.upright = true;
  eo.max_features = 10;
  const Features u = createExtractor(eo)->extract(img);
  EXPECT_EQ(u.descriptors.cols, 64);
  EXPECT_LE(u.size(), 10u);
  for (const auto& kp : u.keypoints) EXPECT_EQ(kp.angle, 270.f);
  // Bad input throws.
  EXPECT_THROW(createExtractor(eo)->extract(cv::Mat()), InputError);
  EXPECT_THROW(createExtractor(eo)->extract(img, cv::Mat::ones(3, 3, CV_8U)), InputError);
  SurfOptions bad;
  bad.octaves = 0;
  EXPECT_THROW(SurfFeature2D{bad}, OptionError);
}

TEST(SurfFeature2DInterface, DetectThenComputeEqualsDetectAndCompute) {
  const cv::Mat img = syntheticImage();
  SurfOptions o;
  o.hessian_threshold = 100;
  auto f = SurfFeature2D::create(o);
  std::vector<cv::KeyPoint> a, b;
  cv::Mat da, db;
  f->detectAndCompute(img, cv::noArray(), a, da);
  f->detect(img, b);
  f->compute(img, b, db);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0.0);
  EXPECT_EQ(f->descriptorSize(), 64);
  EXPECT_EQ(f->descriptorType(), CV_32F);
  EXPECT_EQ(f->defaultNorm(), cv::NORM_L2);
}

}  // namespace
}  // namespace semloc::test

namespace semloc::test {
namespace {

TEST(SurfThreads, SameResultsWithTbbWorkers) {
#ifndef SEMLOC_HAVE_TBB
  GTEST_SKIP() << "semloc built without TBB";
#else
  SEMLOC_REQUIRE_SHARED();
  const cv::Mat gray = cv::imread(issReal("m0000210.jpg").string(), cv::IMREAD_GRAYSCALE);
  surf::SurfOptions one, two;
  two.threads = 2;
  std::vector<cv::KeyPoint> a, b;
  cv::Mat da, db;
  surf::SurfFeature2D(one).detectAndCompute(gray, cv::noArray(), a, da);
  surf::SurfFeature2D(two).detectAndCompute(gray, cv::noArray(), b, db);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].pt, b[k].pt);
  EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0.0);
#endif
}

}  // namespace
}  // namespace semloc::test
