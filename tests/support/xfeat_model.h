#pragma once

// The XFeat model of the shared folder (../shared/models); tests that need it skip with a
// message when it is absent.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/test_paths.h"

namespace semloc::test {

inline std::filesystem::path xfeatModel() { return sharedDir() / "models" / "xfeat_640x480.onnx"; }
inline bool haveXFeat() { return std::filesystem::exists(xfeatModel()); }

#define SEMLOC_REQUIRE_XFEAT()                                                         \
  do {                                                                                 \
    if (!::semloc::test::haveXFeat())                                                  \
      GTEST_SKIP() << "XFeat model not found at " << ::semloc::test::xfeatModel()      \
                   << " (set -DSEMLOC_SHARED_DIR=...); skipping learned-feature test"; \
  } while (0)

}  // namespace semloc::test
