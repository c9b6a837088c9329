#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace semloc::test {

// The shared data folder (../shared beside the repository); tests that need it skip with a
// clear message when it is absent.
inline std::filesystem::path sharedDir() { return SEMLOC_SHARED_DIR; }
inline std::filesystem::path issReal(const std::string& name) {
  return sharedDir() / "data" / "iss-real" / name;
}
inline bool haveShared() { return std::filesystem::exists(sharedDir() / "data" / "iss-real"); }

#define SEMLOC_REQUIRE_SHARED()                                                   \
  do {                                                                            \
    if (!::semloc::test::haveShared())                                            \
      GTEST_SKIP() << "shared data not found at " << ::semloc::test::sharedDir()  \
                   << " (set -DSEMLOC_SHARED_DIR=...); skipping real-image test"; \
  } while (0)

// A fresh temporary folder per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("semloc_test_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  // Set SEMLOC_KEEP_TEST_DIRS=1 to keep the folder for inspection.
  ~TempDir() {
    if (!std::getenv("SEMLOC_KEEP_TEST_DIRS")) std::filesystem::remove_all(path_);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace semloc::test
