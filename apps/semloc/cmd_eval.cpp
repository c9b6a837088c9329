// `semloc eval`: trajectory accuracy of one estimate (--estimate/--groundtruth), the tables over
// a folder of localization runs (--runs/--dataset), or the relative-pose experiment
// (--relpose --map --dataset).
#include <cmath>
#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/evaluation/trajectory_metrics.h"
#include "semloc/map/sparse_map.h"
#include "semloc/pipeline/relpose_experiment.h"
#include "semloc/pipeline/run_tables.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc::cli {

namespace {

struct EvalArgs {
  // form 1
  std::string estimate, groundtruth;
  // form 2
  std::string runs;
  // form 3
  bool relpose = false;
  std::string map, sequences;
  int threads = 0, max_frames = 0;
  bool static_only = false;
  // shared
  std::string dataset, out;
  std::string align = "none";
  double max_dt_s = 0.01;
  double success_m = 0.3, success_deg = 5.0;
};

TrajectoryEvalOptions trajectoryOptions(const EvalArgs& a) {
  TrajectoryEvalOptions o;
  o.align = alignmentFromName(a.align);
  o.max_time_diff_ns = static_cast<int64_t>(std::llround(a.max_dt_s * 1e9));
  o.success_position_m = a.success_m;
  o.success_rotation_deg = a.success_deg;
  o.Check();
  return o;
}

void runOne(const EvalArgs& a) {
  const auto ev = evaluateTrajectory(readTrajectory(a.estimate), readTrajectory(a.groundtruth),
                                     trajectoryOptions(a));
  std::cout << ev.toText();
  if (!a.out.empty()) {
    const std::filesystem::path out = a.out;
    writeFileAtomic(out / "eval.json", ev.toJson().dump(2) + "\n");
    writeFileAtomic(out / "frames.csv", ev.framesCsv());
    std::cout << "wrote " << (out / "eval.json").string() << ", " << (out / "frames.csv").string()
              << "\n";
  }
}

void runRuns(const EvalArgs& a) {
  const LocalizationRuns runs = evaluateRuns(a.runs, a.dataset, trajectoryOptions(a));
  std::cout << runs.toMarkdown();
  if (!a.out.empty()) {
    writeLocalizationTables(runs, a.out);
    std::cout << "\nwrote " << a.out << "/localization.md, localization.csv, localization.json\n";
  }
}

void runRelposeExperimentCmd(const EvalArgs& a) {
  RelposeExperimentOptions o;
  o.sequences = splitList(a.sequences);
  o.threads = a.threads;
  o.max_frames = a.max_frames;
  o.two_view.static_only = a.static_only;
  o.Check();
  const SparseMap map = loadMap(a.map);
  const RelposeExperiment ex = runRelposeExperiment(map, a.dataset, o, terminalProgress("relpose"));
  std::cout << ex.toMarkdown();
  std::cout << "\n"
            << ex.pairs.size() << " pairs in " << ex.wall_seconds << " s (" << ex.mean_ms_pair
            << " ms per pair and mode, " << ex.mean_ms_retrieval
            << " ms per query for retrieval)\n";
  if (!a.out.empty()) {
    writeRelposeTables(ex, a.out);
    std::cout << "wrote " << a.out << "/relpose.md, relpose.csv, relpose.json, relpose_pairs.csv\n";
  }
}

void runEval(const EvalArgs& a) {
  const bool one = !a.estimate.empty() || !a.groundtruth.empty();
  const bool runs = !a.runs.empty();
  const int forms = int(one) + int(runs) + int(a.relpose);
  if (forms != 1)
    throw OptionError(
        "eval: give exactly one of --estimate/--groundtruth, --runs (with --dataset) or "
        "--relpose (with --map and --dataset)");
  if (one) {
    if (a.estimate.empty() || a.groundtruth.empty())
      throw OptionError("eval: --estimate and --groundtruth go together");
    if (!a.dataset.empty() || !a.map.empty())
      throw OptionError("eval: --dataset/--map are not used with --estimate");
    runOne(a);
  } else if (runs) {
    if (a.dataset.empty()) throw OptionError("eval: --runs needs --dataset");
    if (!a.map.empty()) throw OptionError("eval: --map is used with --relpose only");
    runRuns(a);
  } else {
    if (a.map.empty() || a.dataset.empty())
      throw OptionError("eval: --relpose needs --map and --dataset");
    runRelposeExperimentCmd(a);
  }
}

}  // namespace

void registerEval(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand(
      "eval",
      "Trajectory accuracy (APE/ARE, success rate) of one estimate, tables over localization "
      "runs, or the relative-pose experiment");
  cmd->add_option("--estimate", args->estimate, "Estimated trajectory (TUM order, ns or s)");
  cmd->add_option("--groundtruth", args->groundtruth, "Ground-truth trajectory");
  cmd->add_option("--runs", args->runs,
                  "Folder of runs <sequence>/<mode>/trajectory.txt (tables over sequences and "
                  "modes)");
  cmd->add_flag("--relpose", args->relpose,
                "Relative-pose experiment: each query frame against its best map frame");
  cmd->add_option("--dataset", args->dataset,
                  "Dataset folder (<sequence>/groundtruth.txt, map_survey/)");
  cmd->add_option("--map", args->map, "Map file (--relpose)");
  cmd->add_option("--sequences", args->sequences,
                  "--relpose: comma-separated sequences (default: all but map_survey)");
  cmd->add_option("--threads", args->threads, "--relpose: worker threads (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--max-frames", args->max_frames,
                  "--relpose: frames per sequence, evenly spaced (0 = all)")
      ->capture_default_str();
  cmd->add_flag("--static-only", args->static_only,
                "--relpose: pre/post on static classes only (default: all classes)");
  cmd->add_option("--align", args->align, "none | se3 | sim3 (Umeyama)")
      ->check(CLI::IsMember({"none", "se3", "sim3"}))
      ->capture_default_str();
  cmd->add_option("--max-dt", args->max_dt_s, "Association tolerance in seconds")
      ->capture_default_str();
  cmd->add_option("--success-m", args->success_m, "Success bound on position (m)")
      ->capture_default_str();
  cmd->add_option("--success-deg", args->success_deg, "Success bound on rotation (deg)")
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "Output folder (eval.json + frames.csv; localization.*; relpose.*)");
  cmd->callback([args] { runEval(*args); });
}

}  // namespace semloc::cli
