// The pairs file reader (relpose --pairs; hloc's pairs text).
#include <gtest/gtest.h>

#include <string>

#include "semloc/io/pairs_file.h"
#include "semloc/util/atomic_file.h"
#include "support/input_error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

TEST(PairsFile, ReadsPairsSkippingCommentsAndBlankLines) {
  test::TempDir tmp;
  writeFileAtomic(tmp / "p.txt", "# hloc pairs\n\na.png b.png\n  c d   # tail\n\t\n");
  const auto pairs = readPairs(tmp / "p.txt");
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].first, "a.png");
  EXPECT_EQ(pairs[0].second, "b.png");
  EXPECT_EQ(pairs[1].first, "c");
  EXPECT_EQ(pairs[1].second, "d");
}

TEST(PairsFile, BadLineNamesFileAndLine) {
  test::TempDir tmp;
  writeFileAtomic(tmp / "p.txt", "a b\na b c\n");
  const std::string m = test::inputErrorMessage([&] { readPairs(tmp / "p.txt"); });
  EXPECT_NE(m.find("p.txt:2: expected 'image_a image_b'"), std::string::npos) << m;
}

TEST(PairsFile, EmptyOrMissingFileIsRefused) {
  test::TempDir tmp;
  writeFileAtomic(tmp / "p.txt", "# nothing\n\n");
  EXPECT_NE(test::inputErrorMessage([&] { readPairs(tmp / "p.txt"); }).find("no pairs"),
            std::string::npos);
  EXPECT_NE(test::inputErrorMessage([&] { readPairs(tmp / "missing.txt"); }), "");
}

}  // namespace
}  // namespace semloc
