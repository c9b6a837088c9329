// `semloc eval`: trajectory accuracy of one estimate (--estimate/--groundtruth), the tables over
// a folder of localization runs (--runs/--dataset), or the relative-pose experiment
// (--relpose --map --dataset), or detections against ground-truth boxes
// (--detections --groundtruth-detections).
#include <cmath>
#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/evaluation/detection_metrics.h"
#include "semloc/evaluation/trajectory_metrics.h"
#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/pipeline/learned_rows.h"
#include "semloc/pipeline/relpose_experiment.h"
#include "semloc/pipeline/run_tables.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc::cli {

namespace {

// The command's inputs and outputs; the settings are TrajectoryEvalOptions' and
// RelposeExperimentOptions' own fields.
struct EvalArgs {
  // form 1
  std::string estimate, groundtruth;
  // form 2
  std::string runs;
  // form 3
  bool relpose = false;
  std::string map;
  RelposeExperimentOptions relpose_options;
  bool modes_given = false;  // --relpose-modes (else baseline,post with hloc's matches)
  std::function<void()> finish_hloc;
  bool learned = false;  // also the XFeat rows on the same pairs
  ExtractorOptions learned_extractor = ExtractorOptions::xfeat();
  // form 4
  std::string detections, groundtruth_detections;
  DetectionEvalOptions detection_options;
  // shared
  std::string dataset, out;
  TrajectoryEvalOptions trajectory;
};

void runOne(const EvalArgs& a) {
  const Trajectory groundtruth = readTrajectory(a.groundtruth);
  if (groundtruth.empty()) throw InputError(a.groundtruth + ": no poses (empty ground truth)");
  const auto ev = evaluateTrajectory(readTrajectory(a.estimate), groundtruth, a.trajectory);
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
  const LocalizationRuns runs = evaluateRuns(a.runs, a.dataset, a.trajectory);
  std::cout << runs.toMarkdown();
  if (!a.out.empty()) {
    writeLocalizationTables(runs, a.out);
    std::cout << "\nwrote " << a.out << "/localization.md, localization.csv, localization.json\n";
  }
}

// The learned rows: XFeat with mutual nearest neighbours on the pairs of `classical`.
void runLearnedRows(const EvalArgs& a, const SparseMap& map, const RelposeExperiment& classical) {
  RelposeExperimentOptions o = a.relpose_options;
  const uint64_t seed = o.two_view.matcher.seed;
  o.two_view.matcher = MatcherOptions::mutualNearest();
  o.two_view.matcher.seed = seed;
  o.pair_extractor = a.learned_extractor;
  const RelposeExperiment ex =
      runRelposeExperiment(map, a.dataset, o, terminalProgress("relpose xfeat"));
  std::cout << "\n## Learned features (XFeat)\n\n"
            << kLearnedRowsNote << "\n\n"
            << learnedComparisonTable(classical, ex).toMarkdown() << "\n"
            << ex.toMarkdown();
  std::cout << "\n"
            << ex.pairs.size() << " XFeat pairs in " << ex.wall_seconds << " s (" << ex.mean_ms_pair
            << " ms per pair and mode)\n";
  if (!a.out.empty()) {
    const std::filesystem::path dir = std::filesystem::path(a.out) / "learned";
    writeRelposeTables(ex, dir);
    std::cout << "wrote " << dir.string() << "/relpose.md, relpose.csv, relpose.json, "
              << "relpose_pairs.csv, hloc_pairs.txt\n";
  }
}

void runRelposeExperimentCmd(const EvalArgs& a) {
  const RelposeExperimentOptions& o = a.relpose_options;
  const SparseMap map = loadMap(a.map);
  // The model is checked before the long classical run.
  if (a.learned) createExtractor(a.learned_extractor);
  const RelposeExperiment ex = runRelposeExperiment(map, a.dataset, o, terminalProgress("relpose"));
  std::cout << ex.toMarkdown();
  std::cout << "\n"
            << ex.pairs.size() << " pairs in " << ex.wall_seconds << " s (" << ex.mean_ms_pair
            << " ms per pair and mode, " << ex.mean_ms_retrieval
            << " ms per query for retrieval)\n";
  if (!a.out.empty()) {
    writeRelposeTables(ex, a.out);
    std::cout << "wrote " << a.out
              << "/relpose.md, relpose.csv, relpose.json, relpose_pairs.csv, hloc_pairs.txt\n";
  }
  if (a.learned) runLearnedRows(a, map, ex);
}

void runDetectionEval(const EvalArgs& a) {
  const DetectionEvaluation ev = evaluateDetections(
      loadDetections(a.detections), loadDetections(a.groundtruth_detections), a.detection_options);
  std::cout << ev.toText();
  if (!a.out.empty()) {
    const std::filesystem::path out = std::filesystem::path(a.out) / "detection_eval.json";
    writeFileAtomic(out, ev.toJson().dump(2) + "\n");
    std::cout << "wrote " << out.string() << "\n";
  }
}

void runEval(const EvalArgs& a) {
  const bool one = !a.estimate.empty() || !a.groundtruth.empty();
  const bool runs = !a.runs.empty();
  const bool det = !a.detections.empty() || !a.groundtruth_detections.empty();
  const int forms = int(one) + int(runs) + int(a.relpose) + int(det);
  if (forms != 1)
    throw OptionError(
        "eval: give exactly one of --estimate/--groundtruth, --runs (with --dataset), "
        "--relpose (with --map and --dataset) or --detections/--groundtruth-detections");
  if (a.learned && !a.relpose) throw OptionError("eval: --learned goes with --relpose");
  if (a.relpose_options.hloc && !a.relpose)
    throw OptionError("eval: --hloc-features/--hloc-matches go with --relpose");
  if (a.relpose_options.hloc && a.learned)
    throw OptionError("eval: --learned (XFeat) and --hloc-* (hloc's matches) are separate runs");
  if (det) {
    if (a.detections.empty() || a.groundtruth_detections.empty())
      throw OptionError("eval: --detections and --groundtruth-detections go together");
    runDetectionEval(a);
  } else if (one) {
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
  RelposeExperimentOptions& r = args->relpose_options;
  cmd->add_option_function<std::string>(
      "--sequences", [&r](const std::string& s) { r.sequences = splitList(s); },
      "--relpose: comma-separated sequences (default: all but map_survey)");
  cmd->add_option("--threads", r.threads, "--relpose: worker threads (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--max-frames", r.max_frames,
                  "--relpose: frames per sequence, evenly spaced (0 = all)")
      ->capture_default_str();
  cmd->add_flag("--static-only,!--all-classes", r.two_view.static_only,
                "--relpose: pre/post on static classes only (the paper's), or on every detected "
                "class")
      ->capture_default_str();
  addPrePassOptions(cmd, r.two_view.pre_passes, r.two_view.pre_pass_budget, "--relpose: ");
  cmd->add_option_function<std::string>(
         "--relpose-modes",
         [&r, a = args.get()](const std::string& s) {
           a->modes_given = true;
           r.modes.clear();
           for (const std::string& m : splitList(s)) r.modes.push_back(twoViewModeFromName(m));
         },
         "--relpose: comma-separated modes (" + joinList(twoViewModeNames(), ", ") + ")")
      ->default_str(joinList(twoViewModeNames(), ","));
  cmd->add_option_function<std::string>(
         "--five-point",
         [&r](const std::string& s) { r.two_view.pose.ransac = fivePointRansacFromName(s); },
         "--relpose: five-point RANSAC, semloc's own or OpenCV's findEssentialMat")
      ->check(CLI::IsMember({"semloc", "opencv"}))
      ->default_str(fivePointRansacName(r.two_view.pose.ransac));
  args->finish_hloc = addHlocOptions(cmd, r.hloc, "--relpose: ");
  cmd->add_flag("--learned", args->learned,
                "--relpose: also the learned rows, XFeat (top-k) with mutual nearest neighbours "
                "on the same pairs (not SuperGlue)");
  cmd->add_option("--model", args->learned_extractor.model,
                  "--learned: the XFeat ONNX model (default: the model search, $SEMLOC_MODELS)");
  cmd->add_option("--max-features", args->learned_extractor.max_features,
                  "--learned: XFeat top-k (0 = 4096)")
      ->capture_default_str();
  cmd->add_flag("--masked-input", args->learned_extractor.masked_input,
                "--learned: pre runs the network per class on the masked image (the paper's "
                "pre-processing, 1024 points per pass unless --max-features)");
  cmd->add_option("--detections", args->detections,
                  "Estimated detections JSON (AP@IoU per class, mAP, precision/recall)");
  cmd->add_option("--groundtruth-detections", args->groundtruth_detections,
                  "Ground-truth detections JSON (classes matched by name)");
  DetectionEvalOptions& d = args->detection_options;
  cmd->add_option("--iou", d.iou, "--detections: IoU of a correct box")->capture_default_str();
  cmd->add_option("--score", d.score, "--detections: operating score of precision/recall")
      ->capture_default_str();
  TrajectoryEvalOptions& t = args->trajectory;
  cmd->add_option_function<std::string>(
         "--align", [&t](const std::string& s) { t.align = alignmentFromName(s); },
         "none | se3 | sim3 (Umeyama)")
      ->check(CLI::IsMember({"none", "se3", "sim3"}))
      ->default_str(alignmentName(t.align));
  cmd->add_option_function<double>(
         "--max-dt",
         [&t](const double& s) {
           t.max_time_diff_ns = static_cast<int64_t>(std::llround(s * 1e9));
         },
         "Association tolerance in seconds")
      ->default_str(CLI::detail::to_string(static_cast<double>(t.max_time_diff_ns) / 1e9));
  cmd->add_option("--success-m", t.success_position_m, "Success bound on position (m)")
      ->capture_default_str();
  cmd->add_option("--success-deg", t.success_rotation_deg, "Success bound on rotation (deg)")
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "Output folder (eval.json + frames.csv; localization.*; relpose.*; "
                  "detection_eval.json)");
  cmd->callback([args] {
    args->finish_hloc();
    RelposeExperimentOptions& ro = args->relpose_options;
    if (ro.hloc && !args->modes_given) ro.modes = {TwoViewMode::kBaseline, TwoViewMode::kPost};
    runEval(*args);
  });
}

}  // namespace semloc::cli
