#include <iostream>
#include <memory>
#include <optional>
#include <set>

#include "commands.h"
#include "semloc/pipeline/relpose_job.h"

namespace semloc::cli {

namespace {

// The command's inputs; the pairs' settings are RelposeJob's and TwoViewOptions' own fields.
struct RelposeArgs {
  std::string pairs_file;
  std::vector<std::string> pair;
  RelposeJob job;
  std::function<void()> finish_model;
  std::function<void()> finish_hloc;
  DetectorOptions detector;  // --detector

  RelposeArgs() { job.out_dir = "out/relpose"; }
};

void runRelpose(RelposeArgs& a) {
  RelposeJob& job = a.job;
  if (!a.pair.empty()) {
    job.pairs = {{a.pair.at(0), a.pair.at(1)}};
  } else {
    job.pairs = readPairs(a.pairs_file);
  }
  if (!a.detector.model.empty()) {
    // Detect on the pairs' images; the boxes go to OUT/detections.json, which the job reads.
    std::vector<DetectImage> images;
    std::set<std::string> seen;
    for (const auto& [x, y] : job.pairs)
      for (const std::string& name : {x, y})
        if (seen.insert(name).second) images.push_back({name, job.images_dir / name});
    const DetectRun run = runInlineDetector(a.detector, images);
    job.detections = job.out_dir / "detections.json";
    saveDetections(*job.detections, run.detections);
  }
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
  RelposeJob& job = args->job;
  TwoViewOptions& o = job.options;
  cmd->add_option("--images", job.images_dir, "Folder the image names are relative to")->required();
  auto* detections = addPathOption(
      cmd, "--detections", job.detections,
      "Detections JSON, or a folder of YOLO label files <stem>.txt (needed by pre/post)");
  addDetectorOptions(cmd, args->detector, detections);
  addPathOption(
      cmd, "--poses", job.poses,
      "Ground-truth poses: TUM trajectory (with gray.txt) or 'name tx ty tz qx qy qz qw'");
  addPathOption(cmd, "--camera", job.camera,
                "Camera file (JSON/YAML, or Astrobee calib .txt); default: found beside images");
  addPathOption(cmd, "--classes", job.classes, "Class set JSON (default: the detections' own)");
  cmd->add_option_function<std::string>(
         "--mode", [&o](const std::string& m) { o.mode = twoViewModeFromName(m); },
         joinList(twoViewModeNames(), " | "))
      ->check(CLI::IsMember(twoViewModeNames()))
      ->default_str(twoViewModeName(o.mode));
  cmd->add_flag("--static-only,!--all-classes", o.static_only,
                "pre/post: static classes only (the paper's), or every detected class")
      ->capture_default_str();
  addPrePassOptions(cmd, o.pre_passes, o.pre_pass_budget);
  cmd->add_option("--features", o.extractor.name,
                  "Feature extractor: " + joinList(extractorNames(), " | "))
      ->capture_default_str();
  cmd->add_option("--ratio", o.matcher.ratio, "Ratio-test threshold")->capture_default_str();
  cmd->add_flag("--mutual", o.matcher.mutual,
                "Keep only mutual nearest neighbours (xfeat: always, learned features with a "
                "simple mutual-NN matcher, not SuperGlue)");
  cmd->add_option("--max-features", o.extractor.max_features,
                  "Keep the N best keypoints (0 = extractor default; xfeat: 4096)")
      ->capture_default_str();
  cmd->add_flag("--masked-input", o.extractor.masked_input,
                "xfeat pre: the paper's pre-processing, one network pass per class on the masked "
                "image, 1024 points per pass unless --max-features");
  args->finish_model = addModelOption(cmd, o.extractor.model, o.extractor.name, &o.matcher);
  args->finish_hloc = addHlocOptions(cmd, job.hloc);
  cmd->add_option("--ransac-px", o.pose.threshold_px, "RANSAC threshold in pixels")
      ->capture_default_str();
  cmd->add_option_function<std::string>(
         "--five-point", [&o](const std::string& s) { o.pose.ransac = fivePointRansacFromName(s); },
         "Five-point RANSAC: semloc's own or OpenCV's findEssentialMat")
      ->check(CLI::IsMember({"semloc", "opencv"}))
      ->default_str(fivePointRansacName(o.pose.ransac));
  addSeedOption(cmd, {&o.matcher.seed, &o.pose.seed},
                "Seed of the kd-trees and of the five-point and rotation-only RANSACs");
  cmd->add_flag("--draw", job.draw, "Write a PNG of the matches per pair");
  cmd->add_option("--out", job.out_dir, "Output folder")->capture_default_str();
  cmd->callback([args] {
    if (args->pair.empty() && args->pairs_file.empty())
      throw CLI::RequiredError("--pairs or --pair");
    args->finish_model();
    args->finish_hloc();
    runRelpose(*args);
  });
}

}  // namespace semloc::cli
