#include "semloc/pipeline/run_tables.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "semloc/localization/localizer.h"
#include "semloc/synth/synth_options.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

double parseNumber(const std::string& s, const fs::path& file, int line) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw InputError(file.string() + ":" + std::to_string(line) + ": bad number '" + s + "'");
  }
}

// Reads frames.csv (`semloc localize`): rows, localized rows and the confidently wrong ones.
void readFramesCsv(const fs::path& path, const TrajectoryEvalOptions& options, RunEvaluation& r) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path.string() + ": empty file (no header)");
  const auto header = splitCsv(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int c_success = column("success"), c_em = column("error_m"), c_ed = column("error_deg");
  if (c_success < 0) throw InputError(path.string() + ": no 'success' column in the header");
  bool errors_seen = c_em >= 0 && c_ed >= 0;
  int rows = 0, localized = 0, wrong = 0;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    const auto f = splitCsv(line);
    if (f.size() < header.size())
      throw InputError(path.string() + ":" + std::to_string(n) + ": expected " +
                       std::to_string(header.size()) + " fields, got " + std::to_string(f.size()));
    ++rows;
    if (parseNumber(f[c_success], path, n) == 0) continue;
    ++localized;
    if (!errors_seen) continue;
    if (f[c_em].empty() || f[c_ed].empty()) {
      errors_seen = false;  // no ground truth at localization time: use the evaluation
      continue;
    }
    const double em = parseNumber(f[c_em], path, n), ed = parseNumber(f[c_ed], path, n);
    if (em > options.success_position_m + 1e-9 || ed > options.success_rotation_deg + 1e-9) ++wrong;
  }
  r.has_frames_csv = true;
  r.query_frames = rows;
  r.localized = localized;
  if (errors_seen) {
    r.confidently_wrong = wrong;
    r.confidently_wrong_source = "frames.csv";
  }
}

std::vector<std::string> subfolders(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::vector<std::string> orderNames(std::vector<std::string> names,
                                    const std::vector<std::string>& known) {
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::vector<std::string> out;
  for (const auto& k : known)
    if (std::find(names.begin(), names.end(), k) != names.end()) out.push_back(k);
  for (const auto& n : names)
    if (std::find(known.begin(), known.end(), n) == known.end()) out.push_back(n);
  return out;
}

nlohmann::json numberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

double RunEvaluation::localizedShare() const {
  return query_frames > 0 ? static_cast<double>(localized) / query_frames : 0.0;
}

double RunEvaluation::successAmongLocalized() const {
  return localized > 0 ? static_cast<double>(eval.successes) / localized : kNaN;
}

nlohmann::json RunEvaluation::toJson() const {
  return {{"sequence", sequence},
          {"mode", mode},
          {"trajectory", trajectory.string()},
          {"groundtruth", groundtruth.string()},
          {"evaluation", eval.toJson()},
          {"has_frames_csv", has_frames_csv},
          {"query_frames", query_frames},
          {"localized", localized},
          {"not_localized", notLocalized()},
          {"localized_share", localizedShare()},
          {"success_among_localized", numberOrNull(successAmongLocalized())},
          {"confidently_wrong", confidently_wrong},
          {"confidently_wrong_source", confidently_wrong_source}};
}

const RunEvaluation* LocalizationRuns::find(const std::string& sequence,
                                            const std::string& mode) const {
  for (const auto& r : runs)
    if (r.sequence == sequence && r.mode == mode) return &r;
  return nullptr;
}

LocalizationRuns evaluateRuns(const fs::path& runs_dir, const fs::path& dataset_dir,
                              const TrajectoryEvalOptions& options) {
  options.Check();
  if (!fs::is_directory(runs_dir)) throw InputError(runs_dir.string() + ": runs folder not found");
  if (!fs::is_directory(dataset_dir))
    throw InputError(dataset_dir.string() + ": dataset folder not found");
  LocalizationRuns out;
  out.runs_dir = runs_dir;
  out.dataset_dir = dataset_dir;
  out.options = options;

  std::vector<std::string> mode_names;
  std::map<std::string, std::vector<std::string>> modes_of;
  for (const auto& seq : subfolders(runs_dir)) {
    const auto modes = subfolders(runs_dir / seq);
    if (modes.empty()) continue;
    modes_of[seq] = modes;
    mode_names.insert(mode_names.end(), modes.begin(), modes.end());
  }
  if (modes_of.empty())
    throw InputError(runs_dir.string() +
                     ": no runs found (expected <sequence>/<mode>/trajectory.txt)");
  std::vector<std::string> seq_names;
  for (const auto& [s, m] : modes_of) seq_names.push_back(s);
  out.sequences = orderNames(seq_names, synthSequenceNames());
  out.modes = orderNames(mode_names, localizationModeNames());

  for (const auto& seq : out.sequences) {
    const fs::path gt_path = dataset_dir / seq / "groundtruth.txt";
    if (!fs::is_regular_file(gt_path))
      throw InputError(gt_path.string() + ": ground truth not found (for the runs of '" + seq +
                       "')");
    const Trajectory gt = readTrajectory(gt_path);
    const auto& seq_modes = modes_of.at(seq);
    for (const auto& mode : out.modes) {
      if (std::find(seq_modes.begin(), seq_modes.end(), mode) == seq_modes.end()) continue;
      RunEvaluation r;
      r.sequence = seq;
      r.mode = mode;
      r.trajectory = runs_dir / seq / mode / "trajectory.txt";
      r.groundtruth = gt_path;
      if (!fs::is_regular_file(r.trajectory))
        throw InputError(r.trajectory.string() + ": trajectory not found");
      try {
        r.eval = evaluateTrajectory(readTrajectory(r.trajectory), gt, options);
      } catch (const InputError& e) {
        throw InputError(r.trajectory.string() + " against " + gt_path.string() + ": " + e.what());
      }
      r.query_frames = r.eval.groundtruth_frames;
      r.localized = r.eval.estimated_frames;
      r.confidently_wrong = r.eval.associated - r.eval.successes;
      r.confidently_wrong_source = "trajectory";
      const fs::path frames_csv = runs_dir / seq / mode / "frames.csv";
      if (fs::is_regular_file(frames_csv)) readFramesCsv(frames_csv, options, r);
      out.runs.push_back(std::move(r));
    }
  }
  return out;
}

std::vector<Table> LocalizationRuns::tables() const {
  auto errorTable = [&](const std::string& title, bool ape) {
    Table t;
    t.title = title;
    for (const char* g : {"max", "median", "RMSE"})
      for (const auto& m : modes) {
        t.groups.push_back(g);
        t.columns.push_back(m);
      }
    for (const auto& s : sequences) {
      std::vector<double> v;
      for (int g = 0; g < 3; ++g)
        for (const auto& m : modes) {
          const RunEvaluation* r = find(s, m);
          if (!r || r->eval.associated == 0) {
            v.push_back(kNaN);
            continue;
          }
          const ErrorStats& st = ape ? r->eval.ape_m : r->eval.are_deg;
          v.push_back(g == 0 ? st.max : g == 1 ? st.median : st.rmse);
        }
      t.addRow(s, v);
    }
    t.markBest(true);
    return t;
  };
  auto perModeTable = [&](const std::string& title, bool lower_is_better, auto value) {
    Table t;
    t.title = title;
    t.columns = modes;
    for (const auto& s : sequences) {
      std::vector<double> v;
      for (const auto& m : modes) {
        const RunEvaluation* r = find(s, m);
        v.push_back(r ? value(*r) : kNaN);
      }
      t.addRow(s, v);
    }
    t.markBest(lower_is_better);
    return t;
  };
  return {
      errorTable("APE (m)", true),
      errorTable("ARE (deg)", false),
      perModeTable("success rate", false,
                   [](const RunEvaluation& r) { return r.eval.success_rate; }),
      perModeTable("localized share", false,
                   [](const RunEvaluation& r) { return r.localizedShare(); }),
      perModeTable("success among localized", false,
                   [](const RunEvaluation& r) { return r.successAmongLocalized(); }),
      perModeTable("frames not localized", true,
                   [](const RunEvaluation& r) { return static_cast<double>(r.notLocalized()); }),
      perModeTable("confidently wrong frames", true, [](const RunEvaluation& r) {
        return static_cast<double>(r.confidently_wrong);
      })};
}

nlohmann::json LocalizationRuns::toJson() const {
  nlohmann::json runs_json = nlohmann::json::array(), tables_json = nlohmann::json::array();
  for (const auto& r : runs) runs_json.push_back(r.toJson());
  for (const auto& t : tables()) tables_json.push_back(t.toJson());
  return {{"runs_dir", runs_dir.string()},
          {"dataset_dir", dataset_dir.string()},
          {"options",
           {{"max_time_diff_ns", options.max_time_diff_ns},
            {"align", alignmentName(options.align)},
            {"success_position_m", options.success_position_m},
            {"success_rotation_deg", options.success_rotation_deg}}},
          {"sequences", sequences},
          {"modes", modes},
          {"runs", runs_json},
          {"tables", tables_json}};
}

std::string tablesToMarkdown(const std::vector<Table>& tables) {
  std::string out;
  for (size_t i = 0; i < tables.size(); ++i) {
    if (i) out += "\n";
    out += tables[i].toMarkdown();
  }
  return out;
}

std::string tablesToLongCsv(const std::vector<Table>& tables) {
  std::ostringstream s;
  s << "table,sequence,group,column,value,best\n";
  for (const auto& t : tables)
    for (size_t r = 0; r < t.cells.size(); ++r)
      for (size_t c = 0; c < t.columns.size(); ++c) {
        const TableCell& cell = t.cells[r][c];
        s << csvField(t.title) << ',' << csvField(t.row_names[r]) << ','
          << csvField(t.groups.empty() ? std::string() : t.groups[c]) << ','
          << csvField(t.columns[c]) << ',';
        if (std::isfinite(cell.value)) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "%.17g", cell.value);
          s << buf;
        }
        s << ',' << (cell.best ? 1 : 0) << '\n';
      }
  return s.str();
}

std::string LocalizationRuns::toMarkdown() const { return tablesToMarkdown(tables()); }
std::string LocalizationRuns::toCsv() const { return tablesToLongCsv(tables()); }

void writeLocalizationTables(const LocalizationRuns& runs, const fs::path& dir) {
  fs::create_directories(dir);
  writeFileAtomic(dir / "localization.md", runs.toMarkdown());
  writeFileAtomic(dir / "localization.csv", runs.toCsv());
  writeFileAtomic(dir / "localization.json", runs.toJson().dump(2) + "\n");
}

}  // namespace semloc
