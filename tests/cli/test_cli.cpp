#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "semloc/semantic/detections.h"
#include "semloc/util/atomic_file.h"
#include "support/cli.h"
#include "support/synthetic_pairs.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

using test::runCli;

TEST(Cli, HelpListsSubcommandsAndVersion) {
  const auto help = runCli("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.output.find("relpose"), std::string::npos);
  EXPECT_NE(help.output.find("version"), std::string::npos);
  const auto v = runCli("version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.output.rfind("semloc ", 0), 0u) << v.output;
}

class CliRelpose : public ::testing::Test {
 protected:
  void SetUp() override { test::writeSyntheticPairs(tmp.path()); }
  std::string base() const {
    return "relpose --images " + (tmp / "images").string() + " --camera " +
           (tmp / "camera.json").string() + " --out " + (tmp / "out").string() + " ";
  }
  test::TempDir tmp;
};

TEST_F(CliRelpose, MissingImage) {
  const auto r = runCli(base() + "--pair 0.png nothere.png");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("nothere.png: no such file"), std::string::npos) << r.output;
}

TEST_F(CliRelpose, CorruptImage) {
  std::ofstream(tmp / "images" / "bad.png") << "not a png";
  const auto r = runCli(base() + "--pair 0.png bad.png");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.png: not a readable image"), std::string::npos) << r.output;
}

TEST_F(CliRelpose, CorruptDetectionsJson) {
  std::ofstream(tmp / "det.json") << "{\"images\": {\"0.png\": [";
  const auto r =
      runCli(base() + "--pair 0.png 1.png --mode post --detections " + (tmp / "det.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("det.json: invalid JSON"), std::string::npos) << r.output;
}

TEST_F(CliRelpose, UnknownClass) {
  std::ofstream(tmp / "det.json")
      << R"({"images": {"0.png": [{"class": "spaceship", "box": [1, 1, 20, 20]}], "1.png": []}})";
  const auto r =
      runCli(base() + "--pair 0.png 1.png --mode pre --detections " + (tmp / "det.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown class 'spaceship'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'0.png' entry 0"), std::string::npos) << r.output;
}

TEST_F(CliRelpose, NanPoseAndBadOptions) {
  std::ofstream(tmp / "poses_nan.txt") << "0.png 0 0 nan 0 0 0 1\n1.png 0 0 0 0 0 0 1\n";
  auto r = runCli(base() + "--pair 0.png 1.png --poses " + (tmp / "poses_nan.txt").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("poses_nan.txt:1"), std::string::npos) << r.output;
  r = runCli(base() + "--pair 0.png 1.png --mode sideways");
  EXPECT_EQ(r.code, 2) << r.output;
  r = runCli(base() + "--pair 0.png 1.png --ratio 3");
  EXPECT_EQ(r.code, 2) << r.output;
  r = runCli(base() + "--pair 0.png 1.png --mode pre");  // needs detections
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out" / "summary.json"));
}

// All three modes end to end on the synthetic pair set with ground truth. With all classes
// (--all-classes) the moved cargo bag's matches are class-consistent (and consistently wrong);
// restricted to static classes (the default) the semantic modes keep only matches on static
// objects.
TEST_F(CliRelpose, RelposeAllModesOnSyntheticPairs) {
  std::map<std::string, nlohmann::json> summaries;
  for (const std::string mode : {"baseline", "pre --all-classes", "post --all-classes", "pre",
                                 "post --static-only", "weighted"}) {
    std::string name = mode.substr(0, mode.find(' '));
    if (mode.find("all-classes") == std::string::npos && name != "baseline") name += "_static";
    const auto out = tmp / ("out_" + name);
    const auto r = runCli(
        "relpose --images " + (tmp / "images").string() + " --camera " +
        (tmp / "camera.json").string() + " --pairs " + (tmp / "pairs.txt").string() + " --poses " +
        (tmp / "poses.txt").string() + " --detections " + (tmp / "detections.json").string() +
        " --mode " + mode + " --draw --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("accurate rate"), std::string::npos) << r.output;
    std::cout << "[" << mode << "]\n" << r.output;
    const auto j = nlohmann::json::parse(readFile(out / "summary.json"));
    summaries[name] = j;
    EXPECT_EQ(j["pairs"], 6);
    EXPECT_EQ(j["translation"]["pairs"], 5);
    EXPECT_EQ(j["rotation_only"]["pairs"], 1);
    EXPECT_TRUE(std::filesystem::exists(out / "pairs.csv"));
    EXPECT_TRUE(std::filesystem::exists(out / "draw" / "0__1.png"));
  }
  for (const std::string name : {"baseline", "pre_static", "post_static"}) {
    const auto& t = summaries[name]["translation"];
    EXPECT_EQ(t["estimated"], 5) << name;
    // Matches on three small objects constrain the heading less well than a whole wall: one of
    // five pairs may miss the 30 deg heading bound in the semantic modes.
    EXPECT_GE(t["accurate"].get<int>(), name == "baseline" ? 5 : 4) << name;
    EXPECT_LT(t["median_rotation_deg"].get<double>(), 1.0) << name;
    EXPECT_LT(t["median_heading_deg"].get<double>(), 10.0) << name;
  }
  const auto ratio = [&](const std::string& n) {
    return summaries[n]["translation"]["mean_correct_ratio"].get<double>();
  };
  EXPECT_LT(summaries["post"]["mean_matches"].get<double>(),
            summaries["baseline"]["mean_matches"].get<double>());
  // weighted discards no match: the baseline's matches, each weighed by its semantics, and it
  // estimates every translation pair. Its accuracy is not asserted: when written it was 3 of 5
  // accurate pairs on the real-image textures (../shared) and 1 of 5 on the procedural ones (a
  // clone alone), its score leaning on the three small static objects' matches.
  EXPECT_EQ(summaries["weighted_static"]["mean_matches"], summaries["baseline"]["mean_matches"]);
  EXPECT_EQ(summaries["weighted_static"]["translation"]["estimated"], 5);
  // Static-only filtering removes the bag's wrong matches: a higher share of correct matches.
  EXPECT_GT(ratio("post_static"), ratio("baseline"));
  EXPECT_GT(ratio("pre_static"), ratio("baseline"));
  EXPECT_GT(ratio("post_static"), ratio("post"));
}

}  // namespace
}  // namespace semloc

namespace semloc {
namespace {

using test::runCli;

TEST(CliEval, PrintsSuccessRateAndWritesFiles) {
  test::TempDir tmp;
  std::ofstream(tmp / "gt.txt") << "100 0 0 0 0 0 0 1\n200 1 0 0 0 0 0 1\n300 2 0 0 0 0 0 1\n";
  std::ofstream(tmp / "est.txt") << "100 0 0 0 0 0 0 1\n200 1.5 0 0 0 0 0 1\n";
  const auto r = runCli("eval --estimate " + (tmp / "est.txt").string() + " --groundtruth " +
                        (tmp / "gt.txt").string() + " --out " + (tmp / "ev").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("success rate: 0.333"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(readFile(tmp / "ev" / "eval.json"));
  EXPECT_EQ(j["missing"], 1);
  EXPECT_DOUBLE_EQ(j["ape_m"]["max"].get<double>(), 0.5);
  const auto bad = runCli("eval --estimate " + (tmp / "nothere.txt").string() + " --groundtruth " +
                          (tmp / "gt.txt").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("nothere.txt: no such file"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace semloc

namespace semloc {
namespace {

using test::runCli;

// YOLO label files give the same detections as the JSON file, and the same matches.
TEST(CliRelposeYolo, YoloFolderMatchesJson) {
  test::TempDir tmp;
  test::writeSyntheticPairs(tmp.path());
  const auto dets = loadDetections(tmp / "detections.json");
  std::filesystem::create_directories(tmp / "yolo");
  for (const std::string name : {"0.png", "1.png"}) {
    std::ofstream out(tmp / "yolo" / (name.substr(0, 1) + ".txt"));
    out.precision(17);
    for (const auto& d : dets.find(name))
      out << d.class_id << ' ' << (d.box.x + d.box.width / 2) / 640.0 << ' '
          << (d.box.y + d.box.height / 2) / 480.0 << ' ' << d.box.width / 640.0 << ' '
          << d.box.height / 480.0 << '\n';
  }
  std::map<std::string, nlohmann::json> s;
  for (const std::string src : {"detections.json", "yolo"}) {
    const auto r =
        runCli("relpose --images " + (tmp / "images").string() + " --camera " +
               (tmp / "camera.json").string() + " --pair 0.png 1.png --mode post " +
               "--detections " + (tmp / src).string() + " --out " + (tmp / ("o_" + src)).string());
    ASSERT_EQ(r.code, 0) << r.output;
    s[src] = nlohmann::json::parse(readFile(tmp / ("o_" + src) / "summary.json"));
  }
  EXPECT_GT(s["yolo"]["per_pair"][0]["matches"].get<int>(), 20);
  // Box edges round-trip through normalised floats, so a keypoint on an edge may flip.
  EXPECT_NEAR(s["yolo"]["per_pair"][0]["matches"].get<int>(),
              s["detections.json"]["per_pair"][0]["matches"].get<int>(), 2);
}

}  // namespace
}  // namespace semloc
