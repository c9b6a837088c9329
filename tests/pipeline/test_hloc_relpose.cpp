// relpose on hloc's matches: an exact synthetic two-view geometry written as hloc's
// features.h5 / matches.h5 (HDF5 C API), with class-inconsistent outliers added; the pose is
// recovered and `post` keeps exactly the class-consistent matches. Bad inputs from the CLI.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "semloc/camera/camera.h"
#include "semloc/io/hloc_h5.h"
#include "semloc/pipeline/relpose_job.h"
#include "semloc/semantic/detections.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/cli.h"
#include "support/hloc_writer.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

constexpr int kInliers = 80, kOutliers = 60, kUnmatched = 20;

// Two pinhole views of random points; image b's left part (x < 400) is a vent box, its right
// part a light box, image a is one vent box: every true match lands left in b (consistent),
// every outlier lands right in b (inconsistent with a's vent).
struct HlocScene {
  fs::path dir;
  Rigid3 T_world_b = Rigid3::Identity();

  explicit HlocScene(const fs::path& d) : dir(d) {
    Camera cam;
    cam.width = 640;
    cam.height = 480;
    cam.fx = cam.fy = 500;
    cam.cx = 319.5;
    cam.cy = 239.5;
    fs::create_directories(dir / "images");
    saveCamera(dir / "images" / "camera.json", cam);
    const cv::Mat blank(480, 640, CV_8U, cv::Scalar(128));
    cv::imwrite((dir / "images" / "a.png").string(), blank);
    cv::imwrite((dir / "images" / "b.png").string(), blank);
    T_world_b.linear() = Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T_world_b.translation() = Eigen::Vector3d(0.4, 0.05, 0.02);
    writeFileAtomic(dir / "poses.txt",
                    "a.png 0 0 0 0 0 0 1\nb.png 0.4 0.05 0.02 " + quaternion(T_world_b) + "\n");
    DetectionSet det;
    det.images["a.png"] = {{1, 0.9f, cv::Rect2f(0, 0, 640, 480)}};
    det.images["b.png"] = {{1, 0.9f, cv::Rect2f(0, 0, 400, 480)},
                           {2, 0.9f, cv::Rect2f(400, 0, 240, 480)}};
    saveDetections(dir / "detections.json", det);
    writeFileAtomic(dir / "pairs.txt", "a.png b.png\n");

    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(-2, 2), uy(-1.5, 1.5), uz(4, 8);
    std::vector<cv::Point2f> ka, kb;
    while (static_cast<int>(ka.size()) < kInliers) {
      const Eigen::Vector3d X(ux(rng), uy(rng), uz(rng));
      const Eigen::Vector2d pa = cam.project(X), pb = cam.project(T_world_b.inverse() * X);
      if (pa.x() < 0 || pa.x() > 639 || pa.y() < 0 || pa.y() > 479) continue;
      if (pb.x() < 0 || pb.x() > 390 || pb.y() < 0 || pb.y() > 479) continue;
      ka.emplace_back(static_cast<float>(pa.x()), static_cast<float>(pa.y()));
      kb.emplace_back(static_cast<float>(pb.x()), static_cast<float>(pb.y()));
    }
    std::uniform_real_distribution<double> ua(0, 639), ub(410, 639), uv(0, 479);
    for (int i = 0; i < kOutliers + kUnmatched; ++i) {
      ka.emplace_back(static_cast<float>(ua(rng)), static_cast<float>(uv(rng)));
      if (i < kOutliers) kb.emplace_back(static_cast<float>(ub(rng)), static_cast<float>(uv(rng)));
    }
    // b's keypoints stored in reverse order: matches0 must map the indices.
    std::reverse(kb.begin(), kb.end());
    const int nb = static_cast<int>(kb.size());
    std::vector<int> matches0(ka.size(), -1);
    for (int i = 0; i < kInliers + kOutliers; ++i) matches0[i] = nb - 1 - i;
    test::HlocWriter f(dir / "features.h5");
    f.features("a.png", ka, {640, 480});
    f.features("b.png", kb, {640, 480}, test::HlocFloat::kFloat32);
    test::HlocWriter m(dir / "matches.h5");
    m.matches("a.png", "b.png", matches0);
  }

  static std::string quaternion(const Rigid3& T) {
    const Eigen::Quaterniond q(T.linear());
    std::ostringstream o;
    o.precision(17);
    o << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w();
    return o.str();
  }

  RelposeJob job(TwoViewMode mode) const {
    RelposeJob j;
    j.images_dir = dir / "images";
    j.pairs = {{"a.png", "b.png"}};
    j.detections = dir / "detections.json";
    j.poses = dir / "poses.txt";
    j.camera = dir / "images" / "camera.json";
    j.options.mode = mode;
    j.hloc = HlocMatchFiles{dir / "features.h5", dir / "matches.h5"};
    j.out_dir = dir / ("out_" + twoViewModeName(mode));
    return j;
  }
};

#define SEMLOC_REQUIRE_HDF5() \
  if (!hlocSupport()) GTEST_SKIP() << "built without HDF5 (scripts/dev installs libhdf5-dev)"

TEST(HlocRelpose, PoseRecoveredAndPostDropsTheClassInconsistentMatches) {
  SEMLOC_REQUIRE_HDF5();
  test::TempDir tmp;
  const HlocScene scene(tmp.path());
  const RelposeSummary base = runRelposeJob(scene.job(TwoViewMode::kBaseline));
  const RelposeSummary post = runRelposeJob(scene.job(TwoViewMode::kPost));
  ASSERT_EQ(base.records.size(), 1u);
  ASSERT_EQ(post.records.size(), 1u);
  const RelposePairRecord& b = base.records[0];
  const RelposePairRecord& p = post.records[0];
  EXPECT_EQ(b.keypoints_a, kInliers + kOutliers + kUnmatched);
  EXPECT_EQ(b.keypoints_b, kInliers + kOutliers);
  EXPECT_EQ(b.matches, kInliers + kOutliers);
  EXPECT_EQ(p.matches, kInliers);  // exactly the true ones survive the semantic filter
  EXPECT_EQ(p.eval.num_correct, kInliers);
  EXPECT_DOUBLE_EQ(p.eval.correct_ratio, 1.0);
  // Baseline keeps the outliers (a few random ones happen to lie near their epipolar line).
  EXPECT_GE(b.eval.num_correct, kInliers);
  EXPECT_LT(b.eval.correct_ratio, 0.65);
  ASSERT_TRUE(p.eval.estimated);
  EXPECT_LT(p.eval.rotation_deg, 0.05);
  EXPECT_LT(p.eval.heading_deg, 0.5);
  EXPECT_GE(p.inliers, kInliers - 2);
  EXPECT_NE(post.matches_source.find("features.h5"), std::string::npos);
  // 43% outliers: RANSAC still finds the pose from all the matches.
  ASSERT_TRUE(b.eval.estimated);
  EXPECT_LT(b.eval.rotation_deg, 1.0);
  EXPECT_LE(b.inliers, kInliers + 3);
  // pre needs semloc's own features.
  EXPECT_THROW(runRelposeJob(scene.job(TwoViewMode::kPre)), OptionError);
}

// With 1 px at f = 500 and points over two fifths of the image, a sample with one outlier can
// give an essential matrix that takes 81-83 matches (most true ones within 1 px, and two or three
// outliers), beating the true model's 80 under plain RANSAC's count (OpenCV's rule, kept as the
// paper's). So the baseline's pose depends on the samples drawn: over eight seeds it is within
// about half a degree, and exact for some.
TEST(HlocRelpose, BaselineOverSeedsIsCloseAndSometimesExact) {
  SEMLOC_REQUIRE_HDF5();
  test::TempDir tmp;
  const HlocScene scene(tmp.path());
  int exact = 0;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    RelposeJob j = scene.job(TwoViewMode::kBaseline);
    j.options.pose.seed = seed;
    const RelposePairRecord b = runRelposeJob(j).records.at(0);
    ASSERT_TRUE(b.eval.estimated) << seed;
    EXPECT_LT(b.eval.rotation_deg, 1.0) << seed;
    EXPECT_LT(b.eval.heading_deg, 6.0) << seed;
    EXPECT_GE(b.inliers, kInliers) << seed;
    EXPECT_LE(b.inliers, kInliers + 3) << seed;
    exact += b.eval.rotation_deg < 0.01 && b.eval.heading_deg < 0.05;
  }
  EXPECT_GE(exact, 2);
  // OpenCV's RANSAC (a fixed sequence) happens to draw the exact model here.
  RelposeJob j = scene.job(TwoViewMode::kBaseline);
  j.options.pose.ransac = FivePointRansac::kOpenCv;
  const RelposePairRecord b = runRelposeJob(j).records.at(0);
  EXPECT_EQ(b.inliers, kInliers);
  EXPECT_LT(b.eval.rotation_deg, 0.01);
}

TEST(HlocRelpose, CommandLineAndBadInputs) {
  SEMLOC_REQUIRE_HDF5();
  test::TempDir tmp;
  const HlocScene scene(tmp.path());
  const fs::path& d = scene.dir;
  const std::string common =
      "relpose --pairs '" + (d / "pairs.txt").string() + "' --images '" + (d / "images").string() +
      "' --detections '" + (d / "detections.json").string() + "' --poses '" +
      (d / "poses.txt").string() + "' --camera '" + (d / "images" / "camera.json").string() + "'";
  const std::string hloc = " --hloc-features '" + (d / "features.h5").string() +
                           "' --hloc-matches '" + (d / "matches.h5").string() + "'";
  const auto ok = test::runCli(common + hloc + " --mode post --out '" + (d / "cli").string() + "'");
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("matches: hloc"), std::string::npos) << ok.output;
  const auto summary = nlohmann::json::parse(readFile(d / "cli" / "summary.json"));
  EXPECT_EQ(summary["per_pair"][0]["matches"], kInliers);
  EXPECT_EQ(summary["estimated"], 1);

  // Only one of the two files: a usage error.
  EXPECT_EQ(test::runCli(common + " --hloc-features '" + (d / "features.h5").string() + "'").code,
            2);
  // pre with hloc's matches.
  const auto pre = test::runCli(common + hloc + " --mode pre --out '" + (d / "pre").string() + "'");
  EXPECT_EQ(pre.code, 2) << pre.output;
  EXPECT_NE(pre.output.find("'pre'"), std::string::npos) << pre.output;
  // A pair the matches file does not hold; a missing file; a truncated file.
  writeFileAtomic(d / "other.txt", "b.png a.png\na.png a.png\n");
  const auto missing_pair =
      test::runCli("relpose --pairs '" + (d / "other.txt").string() + "' --images '" +
                   (d / "images").string() + "'" + hloc + " --out '" + (d / "o1").string() + "'");
  EXPECT_EQ(missing_pair.code, 2) << missing_pair.output;
  EXPECT_NE(missing_pair.output.find("matches.h5: pair 'a.png' 'a.png': no group"),
            std::string::npos)
      << missing_pair.output;
  EXPECT_FALSE(fs::exists(d / "o1" / "summary.json"));
  const auto no_file =
      test::runCli(common + " --hloc-features '" + (d / "nope.h5").string() + "' --hloc-matches '" +
                   (d / "matches.h5").string() + "' --out '" + (d / "o2").string() + "'");
  EXPECT_EQ(no_file.code, 2) << no_file.output;
  EXPECT_NE(no_file.output.find("nope.h5: no such file"), std::string::npos) << no_file.output;
  fs::copy_file(d / "matches.h5", d / "cut.h5");
  fs::resize_file(d / "cut.h5", fs::file_size(d / "matches.h5") / 2);
  const auto cut = test::runCli(common + " --hloc-features '" + (d / "features.h5").string() +
                                "' --hloc-matches '" + (d / "cut.h5").string() + "' --out '" +
                                (d / "o3").string() + "'");
  EXPECT_EQ(cut.code, 2) << cut.output;
  EXPECT_NE(cut.output.find("cut.h5"), std::string::npos) << cut.output;
  EXPECT_EQ(cut.output.find("HDF5-DIAG"), std::string::npos) << cut.output;
}

}  // namespace
}  // namespace semloc
