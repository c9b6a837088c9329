#include <cmath>
#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/evaluation/trajectory_metrics.h"
#include "semloc/util/atomic_file.h"

namespace semloc::cli {

namespace {

struct EvalArgs {
  std::string estimate, groundtruth, out;
  std::string align = "none";
  double max_dt_s = 0.01;
  double success_m = 0.3, success_deg = 5.0;
};

void runEval(const EvalArgs& a) {
  TrajectoryEvalOptions o;
  o.align = alignmentFromName(a.align);
  o.max_time_diff_ns = static_cast<int64_t>(std::llround(a.max_dt_s * 1e9));
  o.success_position_m = a.success_m;
  o.success_rotation_deg = a.success_deg;
  const auto ev = evaluateTrajectory(readTrajectory(a.estimate), readTrajectory(a.groundtruth), o);
  std::cout << ev.toText();
  if (!a.out.empty()) {
    const std::filesystem::path out = a.out;
    writeFileAtomic(out / "eval.json", ev.toJson().dump(2) + "\n");
    writeFileAtomic(out / "frames.csv", ev.framesCsv());
    std::cout << "wrote " << (out / "eval.json").string() << ", " << (out / "frames.csv").string()
              << "\n";
  }
}

}  // namespace

void registerEval(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand(
      "eval", "Trajectory accuracy: APE/ARE (max, median, RMSE, ...) and success rate");
  cmd->add_option("--estimate", args->estimate, "Estimated trajectory (TUM order, ns or s)")
      ->required();
  cmd->add_option("--groundtruth", args->groundtruth, "Ground-truth trajectory")->required();
  cmd->add_option("--align", args->align, "none | se3 | sim3 (Umeyama)")
      ->check(CLI::IsMember({"none", "se3", "sim3"}))
      ->capture_default_str();
  cmd->add_option("--max-dt", args->max_dt_s, "Association tolerance in seconds")
      ->capture_default_str();
  cmd->add_option("--success-m", args->success_m, "Success bound on position (m)")
      ->capture_default_str();
  cmd->add_option("--success-deg", args->success_deg, "Success bound on rotation (deg)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Folder for eval.json and frames.csv");
  cmd->callback([args] { runEval(*args); });
}

}  // namespace semloc::cli
