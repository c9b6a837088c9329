#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/pipeline/relpose_job.h"

namespace semloc::cli {

namespace {

struct RelposeArgs {
  std::string pairs_file;
  std::vector<std::string> pair;
  std::string images, detections, poses, camera, classes, out = "out/relpose";
  std::string mode = "baseline";
  std::string features = "sift";
  bool static_only = false;
  bool draw = false;
  bool mutual = false;
  double ratio = 0.7;
  double threshold_px = 1.0;
  uint64_t seed = 0;
};

void runRelpose(const RelposeArgs& a) {
  RelposeJob job;
  job.images_dir = a.images;
  if (!a.pair.empty()) {
    job.pairs = {{a.pair.at(0), a.pair.at(1)}};
  } else {
    job.pairs = readPairs(a.pairs_file);
  }
  if (!a.detections.empty()) job.detections = a.detections;
  if (!a.poses.empty()) job.poses = a.poses;
  if (!a.camera.empty()) job.camera = a.camera;
  if (!a.classes.empty()) job.classes = a.classes;
  job.options.mode = twoViewModeFromName(a.mode);
  job.options.static_only = a.static_only;
  job.options.extractor.name = a.features;
  job.options.matcher.ratio = a.ratio;
  job.options.matcher.mutual = a.mutual;
  job.options.matcher.seed = a.seed;
  job.options.pose.seed = a.seed;
  job.options.pose.threshold_px = a.threshold_px;
  job.out_dir = a.out;
  job.draw = a.draw;
  const RelposeSummary s = runRelposeJob(job, terminalProgress("relpose"));
  std::cout << s.toText();
  std::cout << "wrote " << (job.out_dir / "pairs.csv").string() << ", "
            << (job.out_dir / "summary.json").string();
  if (job.draw) std::cout << ", " << (job.out_dir / "draw").string() << "/";
  std::cout << "\n";
}

}  // namespace

void registerRelpose(CLI::App& app) {
  auto args = std::make_shared<RelposeArgs>();
  auto* cmd = app.add_subcommand(
      "relpose", "Two-view relative pose (five-point) with semantic pre-/post-filtering");
  auto* pairs = cmd->add_option("--pairs", args->pairs_file, "File of 'image_a image_b' lines")
                    ->check(CLI::ExistingFile);
  auto* pair = cmd->add_option("--pair", args->pair, "One pair: IMAGE_A IMAGE_B")->expected(2);
  pairs->excludes(pair);
  cmd->add_option("--images", args->images, "Folder the image names are relative to")->required();
  cmd->add_option(
      "--detections", args->detections,
      "Detections JSON, or a folder of YOLO label files <stem>.txt (needed by pre/post)");
  cmd->add_option(
      "--poses", args->poses,
      "Ground-truth poses: TUM trajectory (with gray.txt) or 'name tx ty tz qx qy qz qw'");
  cmd->add_option("--camera", args->camera,
                  "Camera file (JSON/YAML, or Astrobee calib .txt); default: found beside images");
  cmd->add_option("--classes", args->classes, "Class set JSON (default: the detections' own)");
  cmd->add_option("--mode", args->mode, "baseline | pre | post")
      ->check(CLI::IsMember({"baseline", "pre", "post"}))
      ->capture_default_str();
  cmd->add_flag("--static-only", args->static_only, "pre/post: static classes only");
  cmd->add_option("--features", args->features, "Feature extractor: sift | orb | akaze | surf")
      ->capture_default_str();
  cmd->add_option("--ratio", args->ratio, "Ratio-test threshold")->capture_default_str();
  cmd->add_flag("--mutual", args->mutual, "Keep only mutual nearest neighbours");
  cmd->add_option("--ransac-px", args->threshold_px, "RANSAC threshold in pixels")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the kd-trees and the rotation-only RANSAC")
      ->capture_default_str();
  cmd->add_flag("--draw", args->draw, "Write a PNG of the matches per pair");
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->callback([args, cmd] {
    if (args->pair.empty() && args->pairs_file.empty())
      throw CLI::RequiredError("--pairs or --pair");
    (void)cmd;
    runRelpose(*args);
  });
}

}  // namespace semloc::cli
