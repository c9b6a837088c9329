// Fidelity of semloc's SURF to the reference implementation (OpenCV contrib SURF) on real ISS
// images: ../shared/data/surf-reference/.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "features/surf_test_util.h"
#include "semloc/features/surf/surf.h"

namespace semloc::test {
namespace {

struct Case {
  const char* image;
  const char* reference;
  bool upright, extended;
  surf::PatchSampling sampling = surf::PatchSampling::kIntegral;
};

// Readable test names (and no pointer bytes in them).
void PrintTo(const Case& c, std::ostream* os) { *os << c.reference; }

std::string caseName(const ::testing::TestParamInfo<Case>& p) {
  std::string s = p.param.reference;
  s = s.substr(0, s.find(".csv"));
  if (p.param.sampling == surf::PatchSampling::kWindow) s += "_window";
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

class SurfFidelity : public ::testing::TestWithParam<Case> {};

TEST_P(SurfFidelity, MatchesReference) {
  SEMLOC_REQUIRE_SHARED();
  const Case c = GetParam();
  const auto ref_path = surfReference(c.reference);
  if (!std::filesystem::exists(ref_path)) GTEST_SKIP() << "no " << ref_path;
  const cv::Mat gray = cv::imread(issReal(c.image).string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  const RefFeatures ref = readReferenceCsv(ref_path);
  ASSERT_GT(ref.keypoints.size(), 100u);
  surf::SurfOptions o;
  o.hessian_threshold = 400;
  o.upright = c.upright;
  o.extended = c.extended;
  o.sampling = c.sampling;
  auto surf = surf::SurfFeature2D::create(o);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  surf->detectAndCompute(gray, cv::noArray(), kps, desc);
  const Fidelity f = compareToReference(ref, kps, desc);
  std::printf(
      "[fidelity] %s%s%s%s: reference %zu, semloc %zu, found %.1f%%, median position "
      "%.4f px, orientation median %.4f / p90 %.4f deg, descriptor L2 median %.4f / p90 "
      "%.4f, laplacian agree %.1f%%\n",
      c.image, c.upright ? " upright" : "", c.extended ? " extended" : "",
      c.sampling == surf::PatchSampling::kWindow ? " window-sampling" : "", f.ref, f.ours,
      100 * f.found, f.position, f.orientation, f.orientation_p90, f.descriptor, f.descriptor_p90,
      100 * f.laplacian);
  EXPECT_GE(f.found, 0.70);
  if (!c.upright) {
    EXPECT_LT(f.orientation, 10.0);
  }
  EXPECT_LT(f.descriptor, 0.3);
  EXPECT_GE(f.laplacian, 0.99);
  // The goals (met with a wide margin; see docs/RESULTS.md).
  EXPECT_GE(f.found, 0.90);
  EXPECT_LT(f.orientation, 3.0);
  EXPECT_LT(f.descriptor, 0.1);
  EXPECT_EQ(desc.cols, c.extended ? 128 : 64);
}

INSTANTIATE_TEST_SUITE_P(
    Reference, SurfFidelity,
    ::testing::Values(Case{"m0000182.jpg", "m0000182.h400.csv.gz", false, false},
                      Case{"m0000210.jpg", "m0000210.h400.csv.gz", false, false},
                      Case{"m0004025.jpg", "m0004025.h400.csv.gz", false, false},
                      Case{"m0000182.jpg", "m0000182.h400.upright.csv.gz", true, false},
                      Case{"m0000182.jpg", "m0000182.h400.extended.csv.gz", false, true},
                      Case{"m0000182.jpg", "m0000182.h400.csv.gz", false, false,
                           surf::PatchSampling::kWindow}),
    caseName);

}  // namespace
}  // namespace semloc::test
