// `semloc eval --runs RUNS --dataset DATA`: tables over a folder of localization runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "semloc/util/atomic_file.h"
#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;
using test::runCli;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(CliEvalRuns, PrintsTablesAndWritesFiles) {
  test::TempDir tmp;
  write(tmp / "data" / "td_yaw" / "groundtruth.txt",
        "100 0 0 0 0 0 0 1\n200 1 0 0 0 0 0 1\n300 2 0 0 0 0 0 1\n");
  write(tmp / "runs" / "td_yaw" / "baseline" / "trajectory.txt",
        "100 0 0 0 0 0 0 1\n200 1.5 0 0 0 0 0 1\n");
  write(tmp / "runs" / "td_yaw" / "semantic" / "trajectory.txt",
        "100 0 0 0 0 0 0 1\n200 1.1 0 0 0 0 0 1\n300 2 0 0 0 0 0 1\n");
  const auto r = runCli("eval --runs " + (tmp / "runs").string() + " --dataset " +
                        (tmp / "data").string() + " --out " + (tmp / "res").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("**APE (m)**"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| td_yaw | 0.5 | **0.1** |"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| td_yaw | 0.3333 | **1** |"), std::string::npos) << r.output;
  for (const char* f : {"localization.md", "localization.csv", "localization.json"})
    EXPECT_TRUE(fs::exists(tmp / "res" / f)) << f;
  const auto j = nlohmann::json::parse(readFile(tmp / "res" / "localization.json"));
  EXPECT_EQ(j["modes"], (nlohmann::json{"baseline", "semantic"}));

  // Errors: a missing ground truth names the file; forms are exclusive; --runs needs --dataset.
  fs::remove(tmp / "data" / "td_yaw" / "groundtruth.txt");
  const auto bad =
      runCli("eval --runs " + (tmp / "runs").string() + " --dataset " + (tmp / "data").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("td_yaw/groundtruth.txt"), std::string::npos) << bad.output;
  const auto no_data = runCli("eval --runs " + (tmp / "runs").string());
  EXPECT_EQ(no_data.code, 2);
  EXPECT_NE(no_data.output.find("--runs needs --dataset"), std::string::npos) << no_data.output;
  const auto two =
      runCli("eval --runs " + (tmp / "runs").string() + " --estimate a --groundtruth b");
  EXPECT_EQ(two.code, 2);
  EXPECT_NE(two.output.find("exactly one of"), std::string::npos) << two.output;
  const auto none = runCli("eval");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.output.find("exactly one of"), std::string::npos) << none.output;
  const auto half = runCli("eval --estimate a.txt");
  EXPECT_EQ(half.code, 2);
  EXPECT_NE(half.output.find("--estimate and --groundtruth go together"), std::string::npos)
      << half.output;
}

}  // namespace
}  // namespace semloc
