// evaluateRuns on a hand-made runs/dataset tree: 2 sequences x 2 modes with known errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "semloc/pipeline/run_tables.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kSecond = 1'000'000'000;

// "t x y z qx qy qz qw" with a yaw of `yaw_deg` about z.
std::string line(int64_t t, double x, double yaw_deg = 0) {
  const double h = 0.5 * yaw_deg * M_PI / 180;
  std::ostringstream o;
  o << std::setprecision(17) << t << " " << x << " 1 2 0 0 " << std::sin(h) << " " << std::cos(h)
    << "\n";
  return o.str();
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// dataset/td_yaw: 4 frames (1..4 s) at x = 0..3; dataset/iva_ARtag: 3 frames.
// runs/td_yaw/baseline: position errors 0.1, 0.2, 0.5, frame 4 missing; frames.csv too.
// runs/td_yaw/semantic: 0.05 m everywhere, yaw error 6 deg on frame 4.
// runs/iva_ARtag/baseline: empty; runs/iva_ARtag/semantic: exact.
void makeTree(const fs::path& root) {
  std::string gt_yaw, gt_ar, base, sem, exact;
  for (int i = 0; i < 4; ++i) gt_yaw += line((i + 1) * kSecond, i);
  const double base_err[] = {0.1, 0.2, 0.5};
  for (int i = 0; i < 3; ++i) base += line((i + 1) * kSecond, i + base_err[i]);
  for (int i = 0; i < 4; ++i) sem += line((i + 1) * kSecond, i + 0.05, i == 3 ? 6.0 : 0.0);
  for (int i = 0; i < 3; ++i) {
    gt_ar += line((i + 1) * kSecond, 5 + i);
    exact += line((i + 1) * kSecond, 5 + i);
  }
  write(root / "dataset" / "td_yaw" / "groundtruth.txt", gt_yaw);
  write(root / "dataset" / "iva_ARtag" / "groundtruth.txt", gt_ar);
  write(root / "runs" / "td_yaw" / "baseline" / "trajectory.txt", base);
  write(root / "runs" / "td_yaw" / "baseline" / "frames.csv",
        "timestamp_ns,key,success,keypoints,candidates,matches,inliers,rms_px,match_set,error_m,"
        "error_deg,ms_total\n"
        "1000000000,gray/1.png,1,500,20,80,40,0.5,all,0.10000,0.00000,10\n"
        "2000000000,gray/2.png,1,500,20,80,40,0.5,all,0.20000,0.00000,10\n"
        "3000000000,gray/3.png,1,500,20,80,12,0.5,all,0.50000,0.00000,10\n"
        "4000000000,gray/4.png,0,500,20,3,0,0.0,all,,,10\n");
  write(root / "runs" / "td_yaw" / "semantic" / "trajectory.txt", "# nothing wrong here\n" + sem);
  write(root / "runs" / "iva_ARtag" / "baseline" / "trajectory.txt",
        "# timestamp_ns tx ty tz qx qy qz qw\n");
  write(root / "runs" / "iva_ARtag" / "semantic" / "trajectory.txt", exact);
}

TEST(RunTables, OrderNames) {
  EXPECT_EQ(orderNames({"zeta", "semantic", "alpha", "baseline", "semantic"},
                       {"baseline", "semantic", "semantic-fallback"}),
            (std::vector<std::string>{"baseline", "semantic", "alpha", "zeta"}));
}

TEST(RunTables, HandMadeTreeGivesExactTables) {
  test::TempDir tmp;
  makeTree(tmp.path());
  const LocalizationRuns runs = evaluateRuns(tmp / "runs", tmp / "dataset");
  // Known sequence order (td_yaw before iva_ARtag), known mode order.
  EXPECT_EQ(runs.sequences, (std::vector<std::string>{"td_yaw", "iva_ARtag"}));
  EXPECT_EQ(runs.modes, (std::vector<std::string>{"baseline", "semantic"}));
  ASSERT_EQ(runs.runs.size(), 4u);

  const RunEvaluation* b = runs.find("td_yaw", "baseline");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->eval.groundtruth_frames, 4);
  EXPECT_EQ(b->eval.missing, 1);
  EXPECT_NEAR(b->eval.ape_m.max, 0.5, 1e-12);
  EXPECT_NEAR(b->eval.ape_m.median, 0.2, 1e-12);
  EXPECT_NEAR(b->eval.ape_m.rmse, std::sqrt(0.1), 1e-12);
  EXPECT_NEAR(b->eval.success_rate, 0.5, 1e-12);  // the missing frame is a failure
  EXPECT_TRUE(b->has_frames_csv);
  EXPECT_EQ(b->query_frames, 4);
  EXPECT_EQ(b->localized, 3);
  EXPECT_EQ(b->confidently_wrong, 1);  // 0.5 m with 12 inliers
  EXPECT_EQ(b->confidently_wrong_source, "frames.csv");

  const RunEvaluation* s = runs.find("td_yaw", "semantic");
  ASSERT_NE(s, nullptr);
  EXPECT_FALSE(s->has_frames_csv);
  EXPECT_NEAR(s->eval.are_deg.max, 6.0, 1e-9);
  EXPECT_NEAR(s->eval.are_deg.rmse, 3.0, 1e-9);
  EXPECT_NEAR(s->eval.success_rate, 0.75, 1e-12);
  EXPECT_EQ(s->confidently_wrong, 1);
  EXPECT_EQ(s->confidently_wrong_source, "trajectory");

  const RunEvaluation* e = runs.find("iva_ARtag", "baseline");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->eval.associated, 0);  // an empty trajectory is a valid run
  EXPECT_EQ(e->eval.success_rate, 0.0);

  const auto tables = runs.tables();
  ASSERT_EQ(tables.size(), 7u);
  const Table& ape = tables[0];
  EXPECT_EQ(ape.title, "APE (m)");
  EXPECT_EQ(ape.row_names, runs.sequences);
  ASSERT_EQ(ape.columns.size(), 6u);
  EXPECT_EQ(ape.columnLabel(0), "max: baseline");
  EXPECT_EQ(ape.columnLabel(5), "RMSE: semantic");
  // td_yaw: max 0.5 | 0.05, median 0.2 | 0.05, RMSE sqrt(0.1) | 0.05: semantic best everywhere.
  const double want[] = {0.5, 0.05, 0.2, 0.05, std::sqrt(0.1), 0.05};
  for (int c = 0; c < 6; ++c) {
    EXPECT_NEAR(ape.cells[0][c].value, want[c], 1e-12) << c;
    EXPECT_EQ(ape.cells[0][c].best, c % 2 == 1) << c;
  }
  // iva_ARtag: the empty baseline has no APE ("-"); nothing marked with one value per group.
  EXPECT_TRUE(std::isnan(ape.cells[1][0].value));
  EXPECT_EQ(ape.cells[1][0].text, "-");
  EXPECT_NEAR(ape.cells[1][1].value, 0.0, 1e-12);
  for (int c = 0; c < 6; ++c) EXPECT_FALSE(ape.cells[1][c].best);

  const Table& are = tables[1];
  EXPECT_EQ(are.title, "ARE (deg)");
  EXPECT_NEAR(are.cells[0][0].value, 0.0, 1e-9);
  EXPECT_NEAR(are.cells[0][1].value, 6.0, 1e-9);
  EXPECT_TRUE(are.cells[0][0].best);  // max: baseline 0 < 6
  EXPECT_FALSE(are.cells[0][1].best);
  EXPECT_TRUE(are.cells[0][2].best && are.cells[0][3].best);  // median: 0 = 0, a tie

  const Table& sr = tables[2];
  EXPECT_EQ(sr.title, "success rate");
  EXPECT_EQ(sr.columns, runs.modes);
  EXPECT_NEAR(sr.cells[0][0].value, 0.5, 1e-12);
  EXPECT_NEAR(sr.cells[0][1].value, 0.75, 1e-12);
  EXPECT_TRUE(sr.cells[0][1].best);  // higher is better
  EXPECT_FALSE(sr.cells[0][0].best);
  EXPECT_EQ(sr.cells[1][0].value, 0.0);
  EXPECT_EQ(sr.cells[1][1].value, 1.0);
  EXPECT_TRUE(sr.cells[1][1].best);

  // td_yaw baseline: 3 of 4 frames localized, 2 of them within the bounds.
  EXPECT_EQ(b->notLocalized(), 1);
  const Table& share = tables[3];
  EXPECT_EQ(share.title, "localized share");
  EXPECT_NEAR(share.cells[0][0].value, 0.75, 1e-12);
  const Table& among = tables[4];
  EXPECT_EQ(among.title, "success among localized");
  EXPECT_NEAR(among.cells[0][0].value, 2.0 / 3.0, 1e-12);
  // iva_ARtag baseline localized nothing: no success share among localized frames.
  EXPECT_TRUE(std::isnan(among.cells[1][0].value));
  EXPECT_EQ(among.cells[1][0].text, "-");
  const Table& missing = tables[5];
  EXPECT_EQ(missing.title, "frames not localized");
  EXPECT_EQ(missing.cells[0][0].value, 1.0);
  const Table& wrong = tables[6];
  EXPECT_EQ(wrong.cells[0][0].value, 1.0);
  EXPECT_EQ(wrong.cells[1][0].value, 0.0);
  EXPECT_TRUE(wrong.cells[1][0].best && wrong.cells[1][1].best);

  // Markdown: bold best cells, "-" for missing ones.
  const std::string md = runs.toMarkdown();
  EXPECT_NE(md.find("| td_yaw | 0.5 | **0.05** | 0.2 | **0.05** | 0.3162 | **0.05** |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| iva_ARtag | - | 0 |"), std::string::npos) << md;

  // Files: every table cell in the long CSV and in the JSON.
  writeLocalizationTables(runs, tmp / "results");
  for (const char* f : {"localization.md", "localization.csv", "localization.json"})
    EXPECT_TRUE(fs::exists(tmp / "results" / f)) << f;
  const std::string csv = readFile(tmp / "results" / "localization.csv");
  EXPECT_EQ(csv.rfind("table,sequence,group,column,value,best\n", 0), 0u);
  {
    const std::string key = "APE (m),td_yaw,max,semantic,";
    const size_t at = csv.find(key);
    ASSERT_NE(at, std::string::npos) << csv;
    const std::string rest = csv.substr(at + key.size(), csv.find('\n', at) - at - key.size());
    EXPECT_NEAR(std::stod(rest.substr(0, rest.find(','))), 0.05, 1e-12);
    EXPECT_EQ(rest.substr(rest.find(',')), ",1");
  }
  EXPECT_NE(csv.find("APE (m),iva_ARtag,max,baseline,,0\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("success rate,td_yaw,,semantic,0.75,1\n"), std::string::npos) << csv;
  const auto j = nlohmann::json::parse(readFile(tmp / "results" / "localization.json"));
  EXPECT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["tables"].size(), 7u);
  EXPECT_EQ(j["tables"][2]["rows"][0]["values"][1].get<double>(), 0.75);
  EXPECT_TRUE(j["tables"][0]["rows"][1]["values"][0].is_null());
  EXPECT_EQ(j["runs"][0]["evaluation"]["missing"], 1);
}

TEST(RunTables, MissingFilesAreInputErrorsNamingTheFile) {
  test::TempDir tmp;
  makeTree(tmp.path());
  auto message = [&] {
    try {
      evaluateRuns(tmp / "runs", tmp / "dataset");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  fs::remove(tmp / "dataset" / "iva_ARtag" / "groundtruth.txt");
  EXPECT_NE(message().find("iva_ARtag/groundtruth.txt"), std::string::npos) << message();
  makeTree(tmp.path());
  fs::remove(tmp / "runs" / "td_yaw" / "semantic" / "trajectory.txt");
  EXPECT_NE(message().find("td_yaw/semantic/trajectory.txt"), std::string::npos) << message();
  makeTree(tmp.path());
  write(tmp / "runs" / "td_yaw" / "semantic" / "trajectory.txt", "1 2 3\n");
  EXPECT_NE(message().find("td_yaw/semantic/trajectory.txt"), std::string::npos) << message();
  EXPECT_THROW(evaluateRuns(tmp / "nothere", tmp / "dataset"), InputError);
  fs::create_directories(tmp / "empty");
  EXPECT_THROW(evaluateRuns(tmp / "empty", tmp / "dataset"), InputError);
}

}  // namespace
}  // namespace semloc
