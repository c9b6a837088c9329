#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/evaluation/trajectory_metrics.h"
#include "semloc/report/table.h"

namespace semloc {

// One localization run: `<runs>/<sequence>/<mode>/trajectory.txt` against
// `<dataset>/<sequence>/groundtruth.txt`.
struct RunEvaluation {
  std::string sequence, mode;
  std::filesystem::path trajectory, groundtruth;
  TrajectoryEvaluation eval;
  // From `<runs>/<sequence>/<mode>/frames.csv` when present (`semloc localize` output):
  bool has_frames_csv = false;
  int query_frames = 0;  // rows of frames.csv (else: ground-truth frames)
  int localized = 0;     // frames.csv rows with success 1 (else: trajectory lines)
  // Localized frames whose error is beyond the success bounds (inclusive bounds, as the
  // evaluator): from frames.csv's error columns when present, else from the evaluation
  // (associated frames that are not successes).
  int confidently_wrong = 0;
  std::string confidently_wrong_source;  // "frames.csv" | "trajectory"

  int notLocalized() const { return query_frames - localized; }
  double localizedShare() const;         // localized / query_frames (0 without frames)
  double successAmongLocalized() const;  // successes / localized (NaN when none localized)
  nlohmann::json toJson() const;
};

// Every run under a runs folder, evaluated, and the paper-shaped tables over them.
struct LocalizationRuns {
  std::filesystem::path runs_dir, dataset_dir;
  TrajectoryEvalOptions options;
  std::vector<std::string> sequences;  // row order
  std::vector<std::string> modes;      // column order
  std::vector<RunEvaluation> runs;     // sequence-major, modes in `modes` order; absent pairs
                                       // (a mode not run for a sequence) are missing here

  const RunEvaluation* find(const std::string& sequence, const std::string& mode) const;

  // The tables, in this order:
  //   "APE (m)"     groups max / median / RMSE, columns = modes (lower is better)
  //   "ARE (deg)"   the same
  //   "success rate" within the bounds, missing frames as failures (higher is better)
  //   "localized share" frames with a pose / query frames (higher is better)
  //   "success among localized" successes / localized frames (higher is better; "-" when
  //       nothing was localized)
  //   "frames not localized" (lower is better)
  //   "confidently wrong frames" localized but beyond the bounds (lower is better)
  // The best value of each row within each group is marked. A run with no localized frame has
  // no APE/ARE (cells "-"), and a mode not run for a sequence has every cell "-".
  std::vector<Table> tables() const;
  // {"runs_dir", "dataset_dir", "options", "sequences", "modes", "runs": [RunEvaluation],
  //  "tables": [Table::toJson()]}
  nlohmann::json toJson() const;
  std::string toMarkdown() const;  // every table, blank line between
  std::string toCsv() const;       // the tables in long format (tablesToLongCsv)
};

// Discovers `<runs_dir>/<sequence>/<mode>/` folders (each must hold trajectory.txt) and pairs
// each with `<dataset_dir>/<sequence>/groundtruth.txt`. Modes in the order baseline, semantic,
// semantic-fallback, exclude-movable, then any others alphabetically; sequences in
// synthSequenceNames() order for the known names, then the others alphabetically. An empty
// trajectory is a valid run (success rate 0). Throws InputError naming the file when a
// trajectory or ground truth is missing or bad, or when runs_dir holds no run.
LocalizationRuns evaluateRuns(const std::filesystem::path& runs_dir,
                              const std::filesystem::path& dataset_dir,
                              const TrajectoryEvalOptions& options = {});

// Writes localization.md, localization.csv (long format) and localization.json into `dir`
// (created when missing), atomically.
void writeLocalizationTables(const LocalizationRuns& runs, const std::filesystem::path& dir);

// Tables in one long-format CSV: header `table,sequence,group,column,value,best`, one row per
// cell (value in full precision, empty when missing; best 0/1).
std::string tablesToLongCsv(const std::vector<Table>& tables);
// Every table's Markdown, separated by blank lines.
std::string tablesToMarkdown(const std::vector<Table>& tables);

// A JSON number, or null for NaN and infinities (a missing value).
nlohmann::json numberOrNull(double v);

// Orders names: first those of `known` in its order, then the rest alphabetically.
std::vector<std::string> orderNames(std::vector<std::string> names,
                                    const std::vector<std::string>& known);

}  // namespace semloc
