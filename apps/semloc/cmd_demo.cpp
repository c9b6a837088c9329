// `semloc demo`: the main job on the built-in synthetic ISS module.
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>

#include "commands.h"
#include "semloc/pipeline/demo.h"
#include "semloc/util/error.h"

namespace semloc::cli {

namespace {

struct DemoArgs {
  std::string out = "semloc-demo", changes = "heavy", features = "surf", modes;
  bool quick = false, reuse = false;
  uint64_t seed = 1;
  int threads = 0;
  std::string dynamic = "1000:5000";
};

// The command as a user would type it (defaults left out), for the report's inputs block.
std::string commandLine(const DemoArgs& a) {
  const DemoArgs d;
  std::string line = "semloc demo";
  if (a.quick) line += " --quick";
  if (a.out != d.out) line += " --out " + a.out;
  if (a.seed != d.seed) line += " --seed " + std::to_string(a.seed);
  if (a.changes != d.changes) line += " --changes " + a.changes;
  if (a.features != d.features) line += " --features " + a.features;
  if (a.dynamic != d.dynamic) line += " --dynamic " + a.dynamic;
  if (!a.modes.empty()) line += " --modes " + a.modes;
  if (a.threads != d.threads) line += " --threads " + std::to_string(a.threads);
  if (a.reuse) line += " --reuse";
  return line;
}

void runDemoCommand(const DemoArgs& a, const std::string& command_line) {
  DemoOptions o;
  o.out = a.out;
  o.quick = a.quick;
  o.seed = a.seed;
  o.changes = changeLevelFromName(a.changes);
  o.features = a.features;
  o.threads = a.threads;
  o.reuse = a.reuse;
  if (a.dynamic == "0" || a.dynamic == "off") {
    o.dynamic_min = o.dynamic_max = 0;
  } else {
    ExtractorOptions e;
    parseDynamic(a.dynamic, &e);
    o.dynamic_min = e.dynamic_min;
    o.dynamic_max = e.dynamic_max;
  }
  o.command_line = command_line;
  if (!a.modes.empty()) o.modes = splitList(a.modes);
  o.Check();
  auto bars = std::make_shared<std::map<std::string, std::function<void(size_t, size_t)>>>();
  const DemoProgress progress = [bars](const std::string& stage, size_t done, size_t total) {
    auto it = bars->find(stage);
    if (it == bars->end()) it = bars->emplace(stage, terminalProgress("demo: " + stage)).first;
    if (it->second) it->second(done, total);
  };
  const DemoResult r = runDemo(o, progress);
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
  cmd->add_flag("--quick", a->quick,
                "Small run: 60 map frames, td_yaw / iva_kibo_trans / iva_kibo_rot of 15 frames");
  cmd->add_option("--out", a->out, "Output folder")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Dataset and RANSAC seed")->capture_default_str();
  cmd->add_option("--changes", a->changes,
                  "Scene change of the query sessions: none | light | heavy")
      ->check(CLI::IsMember({"none", "light", "heavy"}))
      ->capture_default_str();
  cmd->add_option("--features", a->features, "Extractor of the maps (surf | sift | orb | akaze)")
      ->capture_default_str();
  cmd->add_option("--dynamic", a->dynamic,
                  "Dynamic detector threshold MIN:MAX features over the masked area, or off")
      ->capture_default_str();
  cmd->add_option("--modes", a->modes, "Comma-separated localization modes (default: all four)");
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--reuse", a->reuse,
                "Keep OUT/dataset and OUT/maps when they were made with the same settings");
  cmd->callback([a] { runDemoCommand(*a, commandLine(*a)); });
}

}  // namespace semloc::cli
