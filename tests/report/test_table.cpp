#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "semloc/report/table.h"

namespace semloc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Table apeTable() {
  Table t;
  t.title = "APE (m)";
  t.columns = {"baseline", "semantic", "baseline", "semantic"};
  t.groups = {"max", "max", "median", "median"};
  t.addRow("td_yaw", {0.5, 0.25, 0.01, 0.01});
  t.addRow("iva_kibo_rot", {kNaN, 0.3, 0.02, 0.03});
  return t;
}

TEST(Table, MarksTheBestPerRowWithinEachGroup) {
  Table t = apeTable();
  t.markBest(/*lower_is_better=*/true);
  EXPECT_FALSE(t.cells[0][0].best);
  EXPECT_TRUE(t.cells[0][1].best);
  EXPECT_TRUE(t.cells[0][2].best);  // a tie marks both
  EXPECT_TRUE(t.cells[0][3].best);
  EXPECT_FALSE(t.cells[1][0].best);  // one finite value in the group: nothing marked
  EXPECT_FALSE(t.cells[1][1].best);
  EXPECT_TRUE(t.cells[1][2].best);
  EXPECT_FALSE(t.cells[1][3].best);
  t.markBest("median", /*lower_is_better=*/false);
  EXPECT_TRUE(t.cells[1][3].best);
  EXPECT_FALSE(t.cells[1][2].best);
}

TEST(Table, MarkdownCsvAndJsonCarryTheSameNumbers) {
  Table t = apeTable();
  t.markBest(true);
  const std::string md = t.toMarkdown();
  EXPECT_NE(md.find("**APE (m)**"), std::string::npos);
  EXPECT_NE(md.find("| sequence | max: baseline | max: semantic | median: baseline"),
            std::string::npos);
  EXPECT_NE(md.find("| td_yaw | 0.5 | **0.25** | **0.01** | **0.01** |"), std::string::npos);
  EXPECT_NE(md.find("| iva_kibo_rot | - | 0.3 | **0.02** | 0.03 |"), std::string::npos);
  const std::string csv = t.toCsv();
  EXPECT_NE(csv.find("sequence,max: baseline,max: semantic,median: baseline,median: semantic\n"),
            std::string::npos);
  EXPECT_NE(csv.find("iva_kibo_rot,,0.29999999999999999,"), std::string::npos);
  const auto j = t.toJson();
  EXPECT_TRUE(j["rows"][1]["values"][0].is_null());
  EXPECT_DOUBLE_EQ(j["rows"][0]["values"][1].get<double>(), 0.25);
  EXPECT_TRUE(j["rows"][0]["best"][1].get<bool>());
}

TEST(Table, RefusesARowOfTheWrongWidth) {
  Table t;
  t.columns = {"a", "b"};
  EXPECT_ANY_THROW(t.addRow("x", {1.0}));
}

}  // namespace
}  // namespace semloc
