// hloc's features.h5 / matches.h5: files written by the test with the HDF5 C API
// (support/hloc_writer) in each of hloc's forms, and broken ones.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "semloc/io/hloc_h5.h"
#include "semloc/util/error.h"
#include "support/hloc_writer.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;
using test::HlocFloat;
using test::HlocPairForm;
using test::HlocWriter;

#define SEMLOC_REQUIRE_HDF5() \
  if (!hlocSupport()) GTEST_SKIP() << "built without HDF5 (scripts/dev installs libhdf5-dev)"

// Expects an InputError whose message names `file` and contains `part`.
template <class F>
void expectInputError(const F& f, const fs::path& file, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected '" << part << "')";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

const std::vector<cv::Point2f> kPoints0 = {{0.5f, 1.25f}, {10.0f, 20.5f}, {100.75f, 200.0f}};
const std::vector<cv::Point2f> kPoints1 = {{5.0f, 6.0f}, {7.5f, 8.5f}};

TEST(HlocH5, PairNamesAsHlocWritesThem) {
  EXPECT_EQ(hlocPairName("db/a.jpg", "q/x/b.jpg"), "db-a.jpg/q-x-b.jpg");
  EXPECT_EQ(hlocPairNameOld("db/a.jpg", "b.jpg"), "db-a.jpg_b.jpg");
}

TEST(HlocH5, ReadsKeypointsInFloat32AndFloat16) {
  SEMLOC_REQUIRE_HDF5();
  test::TempDir dir;
  {
    HlocWriter w(dir / "features.h5");
    w.features("seq/gray/1.png", kPoints0, {640, 480}, HlocFloat::kFloat32);
    w.features("2.png", kPoints1, {}, HlocFloat::kFloat16);
  }
  const HlocFeaturesFile f(dir / "features.h5");
  EXPECT_TRUE(f.contains("seq/gray/1.png"));
  EXPECT_FALSE(f.contains("seq/gray/3.png"));
  EXPECT_FALSE(f.contains("nope/x.png"));
  const HlocKeypoints a = f.keypoints("seq/gray/1.png");
  ASSERT_EQ(a.points.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(a.points[i], kPoints0[i]);
  ASSERT_TRUE(a.image_size.has_value());
  EXPECT_EQ(*a.image_size, cv::Size(640, 480));
  ASSERT_EQ(a.scores.size(), 3u);
  EXPECT_FLOAT_EQ(a.scores[0], 0.5f);
  const HlocKeypoints b = f.keypoints("2.png");  // float16: these values are exact in half
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_EQ(b.points[1], kPoints1[1]);
  EXPECT_FALSE(b.image_size.has_value());
}

TEST(HlocH5, ReadsPairsNestedReversedAndOld) {
  SEMLOC_REQUIRE_HDF5();
  test::TempDir dir;
  {
    HlocWriter w(dir / "matches.h5");
    w.matches("q/a.png", "db/b.png", {1, -1, 0});                 // today's form
    w.matches("d.png", "c.png", {2, -1}, HlocPairForm::kNested);  // stored reversed
    w.matches("e.png", "f.png", {-1, 0, 1}, HlocPairForm::kOld);  // old '_' form
  }
  const HlocMatchesFile f(dir / "matches.h5");
  const HlocMatches ab = f.matches("q/a.png", "db/b.png", 3, 2);
  EXPECT_FALSE(ab.reversed);
  EXPECT_EQ(ab.group, "q-a.png/db-b.png");
  ASSERT_EQ(ab.matches.size(), 2u);
  EXPECT_EQ(ab.matches[0].queryIdx, 0);
  EXPECT_EQ(ab.matches[0].trainIdx, 1);
  EXPECT_NEAR(ab.matches[0].distance, 0.1f, 1e-6);
  EXPECT_EQ(ab.matches[1].queryIdx, 2);
  EXPECT_EQ(ab.matches[1].trainIdx, 0);
  // (c, d) is stored as (d, c): matches0 indexes d's 2 keypoints; c has 3.
  const HlocMatches cd = f.matches("c.png", "d.png", 3, 2);
  EXPECT_TRUE(cd.reversed);
  ASSERT_EQ(cd.matches.size(), 1u);
  EXPECT_EQ(cd.matches[0].queryIdx, 2);
  EXPECT_EQ(cd.matches[0].trainIdx, 0);
  const HlocMatches ef = f.matches("e.png", "f.png", 3, 2);
  EXPECT_EQ(ef.group, "e.png_f.png");
  ASSERT_EQ(ef.matches.size(), 2u);
  EXPECT_EQ(ef.matches[1].queryIdx, 2);
  EXPECT_EQ(ef.matches[1].trainIdx, 1);
}

TEST(HlocH5, BadFilesGiveOneInputErrorNamingTheFile) {
  SEMLOC_REQUIRE_HDF5();
  test::TempDir dir;
  const fs::path feat = dir / "features.h5", match = dir / "matches.h5";
  {
    HlocWriter w(feat);
    w.features("a.png", kPoints0, {640, 480});
    w.dataset("wide.png/keypoints", {2, 3}, {1, 2, 3, 4, 5, 6});
    w.dataset("noscores.png/keypoints", {1, 2}, {1, 2});
    w.dataset("noscores.png/scores", {3}, {1, 2, 3});
    w.dataset("nan.png/keypoints", {1, 2}, {1, std::nanf("")});
    w.dataset("empty.png/scores", {1}, {1});
  }
  {
    HlocWriter w(match);
    w.matches("a.png", "b.png", {0, 1});                        // 2 entries for a's 3 keypoints
    w.matches("a.png", "c.png", {0, 5, -1});                    // index 5 of 2 keypoints
    w.dataset("a.png/d.png/matching_scores0", {3}, {1, 1, 1});  // no matches0
  }
  const HlocFeaturesFile f(feat);
  expectInputError([&] { f.keypoints("b.png"); }, feat, "image 'b.png': no such group");
  expectInputError([&] { f.keypoints("wide.png"); }, feat, "'keypoints' is 2 x 3");
  expectInputError([&] { f.keypoints("noscores.png"); }, feat, "'scores' is 3");
  expectInputError([&] { f.keypoints("nan.png"); }, feat, "not finite");
  expectInputError([&] { f.keypoints("empty.png"); }, feat, "no 'keypoints'");
  const HlocMatchesFile m(match);
  expectInputError([&] { m.matches("a.png", "b.png", 3, 2); }, match, "'matches0' is 2");
  expectInputError([&] { m.matches("a.png", "c.png", 3, 2); }, match, "out of range");
  expectInputError([&] { m.matches("a.png", "d.png", 3, 2); }, match, "no group 'a.png/d.png'");
  expectInputError([&] { m.matches("x.png", "y.png", 3, 2); }, match, "no group");

  // Missing, junk, truncated.
  expectInputError([&] { HlocFeaturesFile(dir / "missing.h5"); }, dir / "missing.h5",
                   "no such file");
  { std::ofstream(dir / "junk.h5") << "not hdf5 at all, just text\n"; }
  expectInputError([&] { HlocMatchesFile(dir / "junk.h5"); }, dir / "junk.h5", "not an HDF5");
  const auto size = fs::file_size(feat);
  for (const double frac : {0.2, 0.5, 0.9}) {
    const fs::path cut = dir / ("cut" + std::to_string(int(frac * 10)) + ".h5");
    fs::copy_file(feat, cut);
    fs::resize_file(cut, static_cast<uintmax_t>(size * frac));
    try {
      const HlocFeaturesFile t(cut);
      t.keypoints("a.png");
      ADD_FAILURE() << "truncated at " << frac << " read without error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace semloc
