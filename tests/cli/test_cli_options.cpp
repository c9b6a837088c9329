// The command line's options: bound to the library's options structs (the defaults --help shows
// are the structs'), and the dynamic threshold's one rule.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>

#include "semloc/features/extractor.h"
#include "semloc/localization/localizer.h"
#include "semloc/map/map_builder.h"
#include "semloc/pipeline/demo.h"
#include "semloc/pipeline/two_view.h"
#include "support/cli.h"
#include "support/synthetic_pairs.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

using test::runCli;

// The default --help shows for `option` (CLI11: "  --option TYPE=DEFAULT  help"), or "" when
// it shows none.
std::string shownDefault(const std::string& help, const std::string& option) {
  std::istringstream in(help);
  std::string line;
  const std::regex re("^\\s*(?:-\\w,)?" + option + "\\s+\\S*?=(\\S+)");
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_search(line, m, re)) return m[1];
  return "";
}

TEST(CliOptions, MapBuildDefaultsToSurfWithTheDynamicThreshold) {
  const auto r = runCli("map build --help");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(shownDefault(r.output, "--features"), "surf") << r.output;
  EXPECT_EQ(shownDefault(r.output, "--dynamic"), "1000:5000") << r.output;
  const ExtractorOptions paper = ExtractorOptions::surfDynamic();
  EXPECT_EQ(paper.name, "surf");
  EXPECT_EQ(dynamicRangeText(paper.dynamic_min, paper.dynamic_max), "1000:5000");
  // features: surf at its fixed threshold unless --dynamic is given.
  const auto f = runCli("features --help");
  ASSERT_EQ(f.code, 0) << f.output;
  EXPECT_EQ(shownDefault(f.output, "--features"), "surf") << f.output;
  EXPECT_EQ(shownDefault(f.output, "--dynamic"), "off") << f.output;
}

// The defaults --help shows are the library structs' own (the CLI binds to their fields).
TEST(CliOptions, HelpShowsTheLibraryDefaults) {
  const auto l = runCli("localize --help");
  ASSERT_EQ(l.code, 0) << l.output;
  const LocalizerOptions lo;
  EXPECT_EQ(shownDefault(l.output, "--candidates"), std::to_string(lo.candidates)) << l.output;
  EXPECT_EQ(shownDefault(l.output, "--min-inliers"), std::to_string(lo.min_inliers));
  EXPECT_EQ(shownDefault(l.output, "--ransac-iterations"),
            std::to_string(lo.ransac.max_iterations));
  EXPECT_DOUBLE_EQ(std::stod(shownDefault(l.output, "--ratio")), lo.matcher.ratio);
  EXPECT_DOUBLE_EQ(std::stod(shownDefault(l.output, "--inlier-px")), lo.ransac.inlier_px);
  EXPECT_EQ(shownDefault(l.output, "--mode"), localizationModeName(lo.mode));
  // Every mode name in the help is the library's.
  for (const auto& name : localizationModeNames())
    EXPECT_NE(l.output.find(name), std::string::npos) << name;

  const auto b = runCli("map build --help");
  ASSERT_EQ(b.code, 0) << b.output;
  const MapBuildOptions mo;
  EXPECT_DOUBLE_EQ(std::stod(shownDefault(b.output, "--ratio")), mo.matcher.ratio);
  EXPECT_EQ(shownDefault(b.output, "--temporal"), std::to_string(mo.temporal_neighbours));
  EXPECT_EQ(shownDefault(b.output, "--loss"), mo.bundle.loss);

  const auto d = runCli("demo --help");
  ASSERT_EQ(d.code, 0) << d.output;
  const DemoOptions dd;
  EXPECT_EQ(shownDefault(d.output, "--seed"), std::to_string(dd.seed));
  EXPECT_EQ(shownDefault(d.output, "--features"), dd.features);
  EXPECT_EQ(shownDefault(d.output, "--dynamic"), dynamicRangeText(dd.dynamic_min, dd.dynamic_max));
}

// The pre mode's class passes: the library's default in both subcommands, a bad rule is exit 2.
TEST(CliOptions, PrePassesBoundToTwoViewOptions) {
  const TwoViewOptions tv;
  for (const std::string cmd : {"relpose", "eval"}) {
    const auto h = runCli(cmd + " --help");
    ASSERT_EQ(h.code, 0) << h.output;
    EXPECT_EQ(shownDefault(h.output, "--pre-passes"), prePassesName(tv.pre_passes)) << h.output;
    EXPECT_EQ(shownDefault(h.output, "--pre-pass-budget"), std::to_string(tv.pre_pass_budget));
    const auto r = runCli(cmd + " --pre-passes per-box");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("per-box"), std::string::npos) << r.output;
  }
  const auto l = runCli("localize --help");
  EXPECT_NE(l.output.find("--movable-landmarks"), std::string::npos) << l.output;
  const auto m = runCli("eval --relpose --relpose-modes baseline,sideways");
  EXPECT_EQ(m.code, 2) << m.output;
  EXPECT_NE(m.output.find("sideways"), std::string::npos) << m.output;
}

// --dynamic is `off` or MIN:MAX with 0 < MIN <= MAX, the same for every subcommand.
TEST(CliOptions, DynamicRangeOutsideTheRuleIsExitTwo) {
  for (const std::string cmd : {"features nothere.png", "map build nothere -o m.map", "demo"}) {
    for (const std::string range : {"0:5000", "5000:1000", "1000", "a:b", "10:20x"}) {
      const auto r = runCli(cmd + " --dynamic " + range);
      EXPECT_EQ(r.code, 2) << cmd << " --dynamic " << range << ": " << r.output;
      EXPECT_NE(r.output.find("MIN:MAX"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("'" + range + "'"), std::string::npos) << r.output;
    }
  }
}

// --dynamic given with an extractor other than surf is an error, not ignored.
TEST(CliOptions, DynamicWithSiftIsExitTwo) {
  test::TempDir tmp;
  test::writeSyntheticPairs(tmp.path());
  const std::string image = (tmp / "images" / "0.png").string();
  auto r = runCli("features " + image + " --features sift --dynamic 1000:5000");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("surf"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sift"), std::string::npos) << r.output;
  r = runCli("features " + image + " --features sift --dynamic off");
  EXPECT_EQ(r.code, 0) << r.output;
  r = runCli("features " + image + " --features sift");
  EXPECT_EQ(r.code, 0) << r.output;
}

}  // namespace
}  // namespace semloc
