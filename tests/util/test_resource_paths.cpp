// Run-time lookup of the shipped data and models (src/semloc/util/resource_paths.h) and the
// synthetic generator's texture choice: explicit path, SEMLOC_DATA / SEMLOC_MODELS, beside the
// executable; nothing found is an error that says where it looked.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "semloc/synth/synth_options.h"
#include "semloc/synth/texture_gen.h"
#include "semloc/util/error.h"
#include "semloc/util/resource_paths.h"
#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

// Sets an environment variable for one test (each test runs in its own process under CTest).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_.empty())
      ::unsetenv(name_);
    else
      ::setenv(name_, old_.c_str(), 1);
  }

 private:
  const char* name_;
  std::string old_;
};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ResourcePaths, BesideTheExecutableFindsTheShippedDataAndModels) {
  ::unsetenv("SEMLOC_DATA");
  ::unsetenv("SEMLOC_MODELS");
  EXPECT_EQ(executablePath().filename(), "semloc_tests");
  const fs::path tex = findData("iss-real");
  EXPECT_EQ(tex.filename(), "iss-real");
  EXPECT_TRUE(fs::exists(tex / "m0000182.jpg"));
  EXPECT_TRUE(fs::exists(tex / "m0004050.jpg"));
  // <exe dir>/../share/semloc/...: the build tree's links to the source tree's folders.
  EXPECT_EQ(tex.parent_path().parent_path(),
            (executablePath().parent_path() / ".." / "share" / "semloc").lexically_normal());
  EXPECT_GT(fs::file_size(findModel("xfeat_640x480.onnx")), 1000000u);
  EXPECT_TRUE(fs::exists(findModel("fastestdet_coco_352.onnx")));
  EXPECT_TRUE(fs::exists(findModel("coco.names")));
}

TEST(ResourcePaths, ExplicitPathWinsAndMustExist) {
  test::TempDir tmp;
  std::ofstream(tmp / "m.onnx") << "x";
  EXPECT_EQ(findModel("xfeat_640x480.onnx", tmp / "m.onnx"), tmp / "m.onnx");
  const std::string e = errorOf([&] { findModel("x.onnx", tmp / "nope.onnx", "--model FILE"); });
  EXPECT_NE(e.find((tmp / "nope.onnx").string() + ": not found (given by --model FILE)"),
            std::string::npos)
      << e;
}

TEST(ResourcePaths, EnvironmentComesBeforeTheExecutablesFolder) {
  test::TempDir tmp;
  fs::create_directories(tmp / "iss-real");
  fs::create_directories(tmp / "models");
  std::ofstream(tmp / "models" / "xfeat_640x480.onnx") << "x";
  const ScopedEnv data("SEMLOC_DATA", tmp.path().string());
  const ScopedEnv models("SEMLOC_MODELS", (tmp / "models").string());
  EXPECT_EQ(findData("iss-real"), tmp / "iss-real");
  EXPECT_EQ(findModel("xfeat_640x480.onnx"), tmp / "models" / "xfeat_640x480.onnx");
  // What the environment's folder lacks is still found beside the executable.
  EXPECT_NE(findModel("coco.names"), tmp / "models" / "coco.names");
  ASSERT_EQ(resourceSearchDirs(ResourceKind::kData).size(), 2u);
  EXPECT_EQ(resourceSearchDirs(ResourceKind::kData)[0].origin, "SEMLOC_DATA");
}

TEST(ResourcePaths, NotFoundSaysWhereItLookedAndHowToFixIt) {
  test::TempDir tmp;
  const ScopedEnv data("SEMLOC_DATA", tmp.path().string());
  const std::string e = errorOf([] { findData("no-such-data", {}, "--textures DIR"); });
  EXPECT_NE(e.find("data 'no-such-data' not found; looked in:"), std::string::npos) << e;
  EXPECT_NE(e.find((tmp / "no-such-data").string() + " (SEMLOC_DATA)"), std::string::npos) << e;
  EXPECT_NE(e.find("share/semloc/data/no-such-data (beside the executable)"), std::string::npos)
      << e;
  EXPECT_NE(e.find("pass --textures DIR, or set SEMLOC_DATA=DIR"), std::string::npos) << e;
}

TEST(SynthTextures, DefaultProceduralOrAFolderNeverASilentSwitch) {
  ::unsetenv("SEMLOC_DATA");
  EXPECT_EQ(resolveSynthTextureDir(""), findData("iss-real"));
  EXPECT_TRUE(resolveSynthTextureDir("procedural").empty());
  EXPECT_TRUE(TextureFactory(resolveSynthTextureDir("")).usesRealImages());
  EXPECT_EQ(TextureFactory(resolveSynthTextureDir("")).realImageNames().size(), 7u);
  EXPECT_FALSE(TextureFactory(resolveSynthTextureDir("procedural")).usesRealImages());
  test::TempDir tmp;
  EXPECT_NE(errorOf([&] {
              resolveSynthTextureDir((tmp / "none").string());
            }).find("texture folder " + (tmp / "none").string() + " not found"),
            std::string::npos);
  const std::string e = errorOf([&] { TextureFactory{tmp.path()}; });
  EXPECT_NE(e.find(tmp.path().string() + ": no texture image"), std::string::npos) << e;
}

TEST(SynthTextures, CliStopsWhenTheDefaultImagesAreMissing) {
  test::TempDir tmp;
  fs::create_directories(tmp / "empty");
  // A copy of the binary with no share/semloc beside it, as a lone executable would be.
  fs::create_directories(tmp / "bin");
  fs::copy_file(SEMLOC_CLI, tmp / "bin" / "semloc");
  const std::string lone = (tmp / "bin" / "semloc").string();
  const std::string args = " synth --out " + (tmp / "d").string() +
                           " --frames 1 --map-frames 2 --sequences td_yaw --stats-frames 0";
  auto r = test::runCommand("env -u SEMLOC_DATA " + lone + args + " 2>&1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("data 'iss-real' not found; looked in:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pass --textures DIR (or --textures procedural)"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(tmp / "d" / "scene.json"));
  r = test::runCommand("env -u SEMLOC_DATA " + lone + args + " --textures " +
                       (tmp / "empty").string() + " 2>&1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no texture image"), std::string::npos) << r.output;
  r = test::runCommand(lone + args + " --textures procedural 2>&1");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(tmp / "d" / "scene.json"));
}

}  // namespace
}  // namespace semloc
