// End to end: `semloc demo --quick` writes the dataset, both maps, every run, the tables and the
// report; every number of the Markdown tables comes from the JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct MdTable {
  std::string title;
  std::vector<std::string> rows;                // row names
  std::vector<std::vector<std::string>> cells;  // without the row name
};

std::vector<std::string> splitRow(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return out;
}

// Markdown tables as Table::toMarkdown writes them: "**title**", blank, header, separator, rows.
std::vector<MdTable> parseMarkdownTables(const std::string& md) {
  std::vector<MdTable> tables;
  std::istringstream in(md);
  std::string line;
  int state = 0;  // 0: outside, 1: header seen, 2: separator seen (rows follow)
  std::string title;
  while (std::getline(in, line)) {
    if (line.rfind("**", 0) == 0 && line.size() > 4 && line.substr(line.size() - 2) == "**") {
      title = line.substr(2, line.size() - 4);
      state = 0;
      continue;
    }
    if (line.rfind("|", 0) != 0) {
      state = 0;
      continue;
    }
    if (state == 0) {
      tables.push_back({title, {}, {}});
      state = 1;
    } else if (state == 1) {
      state = 2;  // |---|
    } else {
      auto cells = splitRow(line);
      tables.back().rows.push_back(cells.front());
      cells.erase(cells.begin());
      tables.back().cells.push_back(cells);
    }
  }
  return tables;
}

// Every cell of every Markdown table equals the JSON table's value at the same place, to the
// printed precision; "-" where the JSON has null; bold exactly where the JSON says best.
void expectMarkdownFromJson(const std::string& md, const nlohmann::json& json_tables,
                            const std::string& what) {
  const auto tables = parseMarkdownTables(md);
  ASSERT_EQ(tables.size(), json_tables.size()) << what;
  int numbers = 0;
  for (size_t t = 0; t < tables.size(); ++t) {
    const auto& jt = json_tables[t];
    EXPECT_EQ(tables[t].title, jt["title"].get<std::string>()) << what;
    ASSERT_EQ(tables[t].rows.size(), jt["rows"].size()) << what << " " << tables[t].title;
    for (size_t r = 0; r < tables[t].rows.size(); ++r) {
      const auto& jr = jt["rows"][r];
      EXPECT_EQ(tables[t].rows[r], jr["name"].get<std::string>());
      ASSERT_EQ(tables[t].cells[r].size(), jr["values"].size());
      for (size_t c = 0; c < tables[t].cells[r].size(); ++c) {
        std::string cell = tables[t].cells[r][c];
        const bool bold = cell.size() > 4 && cell.rfind("**", 0) == 0;
        if (bold) cell = cell.substr(2, cell.size() - 4);
        EXPECT_EQ(bold, jr["best"][c].get<bool>()) << what << " " << tables[t].title << " " << cell;
        const auto& v = jr["values"][c];
        if (cell == "-") {
          EXPECT_TRUE(v.is_null()) << what << " " << tables[t].title;
          continue;
        }
        ASSERT_TRUE(v.is_number()) << what << " " << tables[t].title << " cell " << cell;
        const double printed = std::stod(cell), value = v.get<double>();
        EXPECT_NEAR(printed, value, 1e-3 * std::max(1e-9, std::abs(value)) + 1e-12)
            << what << " " << tables[t].title << " row " << tables[t].rows[r];
        ++numbers;
      }
    }
  }
  EXPECT_GT(numbers, 10) << what;
}

TEST(DemoEndToEnd, QuickWritesEverythingAndTheTablesComeFromTheJson) {
  test::TempDir tmp;
  const fs::path out = tmp / "demo";
  const auto r = test::runCli("demo --quick --threads 2 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;

  const auto demo = nlohmann::json::parse(slurp(out / "demo.json"));
  const std::vector<std::string> sequences = {"td_yaw", "iva_kibo_trans", "iva_kibo_rot"};
  const std::vector<std::string> modes = {"baseline", "semantic", "semantic-fallback",
                                          "exclude-movable", "semantic-weighted"};
  EXPECT_EQ(demo["sequences"].get<std::vector<std::string>>(), sequences);
  EXPECT_EQ(demo["modes"].get<std::vector<std::string>>(), modes);
  EXPECT_GE(demo["stages"].size(), 6u);

  // The dataset and the maps.
  EXPECT_TRUE(fs::exists(out / "dataset" / "scene.json"));
  EXPECT_TRUE(fs::exists(out / "maps" / "full.map"));
  EXPECT_TRUE(fs::exists(out / "maps" / "semantic.map"));
  EXPECT_LT(fs::file_size(out / "maps" / "semantic.map"), fs::file_size(out / "maps" / "full.map"));
  // Every sequence in every mode.
  for (const auto& s : sequences)
    for (const auto& m : modes) {
      EXPECT_TRUE(fs::exists(out / "runs" / s / m / "trajectory.txt")) << s << " " << m;
      EXPECT_TRUE(fs::exists(out / "runs" / s / m / "frames.csv")) << s << " " << m;
    }

  // Tables: Markdown from JSON, CSV present, printed to the terminal.
  const fs::path res = out / "results";
  const auto loc = nlohmann::json::parse(slurp(res / "localization.json"));
  expectMarkdownFromJson(slurp(res / "localization.md"), loc["tables"], "localization");
  const auto rel = nlohmann::json::parse(slurp(res / "relpose.json"));
  expectMarkdownFromJson(slurp(res / "relpose.md"), rel["tables"], "relpose");
  EXPECT_TRUE(fs::exists(res / "localization.csv"));
  EXPECT_TRUE(fs::exists(res / "relpose.csv"));
  EXPECT_TRUE(fs::exists(res / "relpose_pairs.csv"));
  EXPECT_NE(r.output.find("success rate"), std::string::npos) << r.output;

  // The report: one self-contained HTML file naming its inputs.
  const std::string html = slurp(out / "report" / "index.html");
  ASSERT_FALSE(html.empty());
  EXPECT_NE(html.find("<html"), std::string::npos);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(std::regex_search(html, std::regex(R"(src="(?!data:))")), false);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("simulated detector"), std::string::npos);
  EXPECT_NE(html.find("surf"), std::string::npos);
  for (const auto& s : sequences) EXPECT_NE(html.find(s), std::string::npos) << s;

  // It renders in headless Chromium without console messages (where chromium is installed).
  if (!fs::exists("/usr/bin/chromium")) {
    std::cout << "[ SKIPPED  ] render check: chromium not installed (apt-get install chromium)\n";
    return;
  }
  const auto shot = tmp / "report.png";
  const test::CliResult check = test::checkReport(out / "report" / "index.html", shot, "1280,4000");
  EXPECT_EQ(check.code, 0) << check.output;
  EXPECT_GT(fs::file_size(shot), 10000u) << check.output;
}

}  // namespace
}  // namespace semloc
