// The `semloc features` subcommand.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc::test {
namespace {

// The output of `semloc ARGS`, with its exit code in *rc.
std::string runCli(const std::string& args, int* rc) {
  const CliResult r = test::runCli(args);
  *rc = r.code;
  return r.output;
}

TEST(FeaturesCli, WritesReferenceColumns) {
  SEMLOC_REQUIRE_SHARED();
  TempDir tmp;
  const auto csv = tmp / "f.csv";
  int rc = 0;
  const std::string out =
      runCli("features '" + issReal("m0000182.jpg").string() +
                 "' --features surf --threshold 400 --repeat 2 --out '" + csv.string() + "'",
             &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("keypoints 1471"), std::string::npos) << out;
  EXPECT_NE(out.find("time_ms"), std::string::npos) << out;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("x,y,size,angle,response,octave,laplacian,d0,", 0), 0u) << header;
  EXPECT_NE(header.find(",d63"), std::string::npos);
  size_t rows = 0;
  while (std::getline(in, line)) rows += !line.empty();
  EXPECT_EQ(rows, 1471u);
}

TEST(FeaturesCli, DynamicAndBadOptions) {
  SEMLOC_REQUIRE_SHARED();
  int rc = 0;
  std::string out = runCli("features '" + issReal("m0004025.jpg").string() +
                               "' --dynamic 300:400 --dynamic-method sequential",
                           &rc);
  EXPECT_EQ(rc, 0) << out;
  out = runCli("features '" + issReal("m0004025.jpg").string() + "' --dynamic 5:1", &rc);
  EXPECT_EQ(rc, 2) << out;
  out = runCli("features /nonexistent.png", &rc);
  EXPECT_EQ(rc, 2) << out;
}

// --threads N: the same keypoints and descriptors (byte-identical CSV) as one thread.
TEST(FeaturesCli, ThreadsGiveIdenticalOutput) {
  SEMLOC_REQUIRE_SHARED();
  TempDir tmp;
  std::string image = "'";
  image += issReal("m0000182.jpg").string();
  image += "'";
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  int rc = 0;
  const char* variants[] = {"", " --extended", " --dynamic 1000:5000"};
  for (const char* extra : variants) {
    const auto one = tmp / "t1.csv", four = tmp / "t4.csv";
    std::string args = "features ";
    args += image;
    args += extra;
    std::string out = runCli(args + " --threads 1 --out " + one.string(), &rc);
    ASSERT_EQ(rc, 0) << out;
    out = runCli(args + " --threads 4 --out " + four.string(), &rc);
    ASSERT_EQ(rc, 0) << out;
    const std::string a = slurp(one), b = slurp(four);
    EXPECT_GT(a.size(), 10000u);
    EXPECT_TRUE(a == b) << "options '" << extra << "': 1 and 4 threads differ";
  }
  runCli("features " + image + " --features sift --threads 2", &rc);
  EXPECT_EQ(rc, 2);
  runCli("features " + image + " --threads 0", &rc);
  EXPECT_EQ(rc, 2);
}

}  // namespace
}  // namespace semloc::test
