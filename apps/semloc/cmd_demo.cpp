// `semloc demo`: the main job on the built-in synthetic ISS module.
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/pipeline/demo.h"
#include "semloc/pipeline/demo_detections.h"
#include "semloc/util/error.h"

namespace semloc::cli {

namespace {

// The command's settings are DemoOptions' own fields.
struct DemoArgs {
  DemoOptions o;
  std::function<void()> finish_extractor;
};

// The command as a user would type it (defaults left out), for the report's inputs block.
std::string commandLine(const DemoOptions& o) {
  const DemoOptions d;
  std::string line = "semloc demo";
  if (o.quick) line += " --quick";
  if (o.out != d.out) line += " --out " + o.out.string();
  if (o.seed != d.seed) line += " --seed " + std::to_string(o.seed);
  if (o.changes != d.changes) line += " --changes " + changeLevelName(o.changes);
  if (o.features != d.features) line += " --features " + o.features;
  // --dynamic's default: the struct's for surf, off for the other extractors.
  const std::string dynamic = dynamicRangeText(o.dynamic_min, o.dynamic_max);
  if (dynamic !=
      (o.features == d.features ? dynamicRangeText(d.dynamic_min, d.dynamic_max) : "off"))
    line += " --dynamic " + dynamic;
  if (o.modes != d.modes) line += " --modes " + joinList(o.modes, ",");
  if (o.textures != d.textures) line += " --textures " + o.textures;
  if (o.threads != d.threads) line += " --threads " + std::to_string(o.threads);
  if (!o.learned) line += " --no-learned";
  if (!o.model.empty()) line += " --model " + o.model;
  if (o.detections != d.detections) line += " --detections " + o.detections;
  if (!o.detector.empty()) line += " --detector " + o.detector;
  if (o.reuse) line += " --reuse";
  return line;
}

void runDemoCommand(DemoOptions o) {
  o.command_line = commandLine(o);
  const DemoResult r = runDemo(o, stageProgress("demo"));
  for (const auto& note : r.notes) std::cerr << "semloc demo: " << note << "\n";
  std::cout << r.tables_markdown;
  std::cout << "\nstage                 seconds\n";
  for (const auto& s : r.stages)
    std::cout << std::left << std::setw(20) << s.name << std::right << std::setw(10) << std::fixed
              << std::setprecision(1) << s.seconds << "\n";
  std::cout << std::left << std::setw(20) << "total" << std::right << std::setw(10)
            << r.total_seconds << "\n";
  if (!r.report.empty()) std::cout << "report: " << r.report.string() << "\n";
  std::cout << "outputs under " << r.out.string() << "\n";
}

}  // namespace

void registerDemo(CLI::App& app) {
  auto a = std::make_shared<DemoArgs>();
  auto* cmd = app.add_subcommand(
      "demo",
      "The main job: synthetic ISS module, full and semantic maps, every sequence in every "
      "mode, relative-pose experiment, tables and an HTML report");
  DemoOptions& o = a->o;
  cmd->add_flag("--quick", o.quick,
                "Small run: 60 map frames, td_yaw / iva_kibo_trans / iva_kibo_rot of 15 frames");
  cmd->add_option("--out", o.out, "Output folder")->capture_default_str();
  cmd->add_option("--seed", o.seed, "Dataset and RANSAC seed")->capture_default_str();
  cmd->add_option_function<std::string>(
         "--changes", [&o](const std::string& c) { o.changes = changeLevelFromName(c); },
         "Scene change of the query sessions: none | light | heavy")
      ->check(CLI::IsMember({"none", "light", "heavy"}))
      ->default_str(changeLevelName(o.changes));
  a->finish_extractor = addExtractorOptions(cmd, o.features, o.dynamic_min, o.dynamic_max);
  cmd->add_option_function<std::string>(
         "--modes", [&o](const std::string& m) { o.modes = splitList(m); },
         "Comma-separated localization modes")
      ->default_str(joinList(o.modes, ","));
  cmd->add_option("--textures", o.textures,
                  "Wall textures: a folder of images, or 'procedural' (default: the ISS images "
                  "shipped in share/semloc/data/iss-real)");
  cmd->add_option("--threads", o.threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--learned,!--no-learned", o.learned,
                "Relative pose: also the learned rows (XFeat + mutual NN on the same pairs; left "
                "out with a message when the model is not found)")
      ->capture_default_str();
  cmd->add_option("--model", o.model,
                  "The XFeat ONNX model (default: xfeat_640x480.onnx in $SEMLOC_MODELS, then in "
                  "share/semloc/models beside the executable)");
  cmd->add_option("--detections", o.detections,
                  "The boxes of maps, localization and relative pose: simulated (the dataset's "
                  "simulated detector), or also a second pass beside it with learned (a detector "
                  "run on the images) or gt (ground-truth boxes)")
      ->check(CLI::IsMember(demoDetectionsNames()))
      ->capture_default_str();
  cmd->add_option("--detector", o.detector,
                  "--detections learned: the ONNX detector (default: the shipped ISS model, " +
                      std::string(kIssDetectorModelName) + ")");
  cmd->add_flag("--reuse", o.reuse,
                "Keep OUT/dataset and OUT/maps when they were made with the same settings");
  cmd->callback([a] {
    a->finish_extractor();
    runDemoCommand(a->o);
  });
}

}  // namespace semloc::cli
