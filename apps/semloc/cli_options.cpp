// Option helpers shared by several subcommands.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "commands.h"
#include "semloc/features/extractor.h"

namespace semloc::cli {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string joinList(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::function<void()> addExtractorOptions(CLI::App* cmd, std::string& name, int& dynamic_min,
                                          int& dynamic_max) {
  cmd->add_option("--features", name, "Feature extractor: " + joinList(extractorNames(), " | "))
      ->capture_default_str();
  const std::string shown = dynamicRangeText(dynamic_min, dynamic_max);
  auto* dynamic =
      cmd->add_option_function<std::string>(
             "--dynamic",
             [&dynamic_min, &dynamic_max](const std::string& text) {
               parseDynamicRange(text, dynamic_min, dynamic_max);
             },
             "Dynamic detector threshold (surf only): keep the feature count in MIN:MAX "
             "(0 < MIN <= MAX), or off" +
                 std::string(shown == "off" ? "" : "; other extractors: off"))
          ->type_name("MIN:MAX|off")
          ->default_str(shown);
  return [dynamic, &name, &dynamic_min, &dynamic_max] {
    if (dynamic->count() == 0 && name != "surf") dynamic_min = dynamic_max = 0;
  };
}

std::function<void()> addModelOption(CLI::App* cmd, std::string& model, const std::string& name,
                                     MatcherOptions* matcher) {
  cmd->add_option("--model", model,
                  "xfeat: the ONNX model file (default: xfeat_640x480.onnx in $SEMLOC_MODELS, "
                  "then in share/semloc/models beside the executable)");
  return [cmd, &name, matcher] {
    if (!matcher || name != "xfeat") return;
    const CLI::Option* ratio = cmd->get_option_no_throw("--ratio");
    // MatcherOptions::mutualNearest's rule, keeping the command's other matcher settings.
    if (!ratio || ratio->count() == 0) matcher->ratio = MatcherOptions::mutualNearest().ratio;
    matcher->mutual = true;
  };
}

CLI::Option* addPathOption(CLI::App* cmd, const std::string& name,
                           std::optional<std::filesystem::path>& path, const std::string& help) {
  return cmd->add_option_function<std::string>(
      name, [&path](const std::string& s) { path = s; }, help);
}

void addPrePassOptions(CLI::App* cmd, PrePasses& passes, int& budget, const std::string& scope) {
  cmd->add_option_function<std::string>(
         "--pre-passes", [&passes](const std::string& p) { passes = prePassesFromName(p); },
         scope +
             "pre: one detection pass per class, budget by mask area (per-class), a fixed "
             "budget per pass (per-class-fixed), or one pass in the union of the boxes")
      ->check(CLI::IsMember(prePassesNames()))
      ->default_str(prePassesName(passes));
  cmd->add_option("--pre-pass-budget", budget, scope + "per-class-fixed: features per pass")
      ->capture_default_str();
}

void addDetectorOptions(CLI::App* cmd, DetectorOptions& d, CLI::Option* detections) {
  auto* model = cmd->add_option("--detector", d.model,
                                "ONNX detector run on the images instead of a detections file "
                                "(semloc detect; its card beside it)");
  if (detections) model->excludes(detections);
  addPathOption(cmd, "--detector-card", d.card, "--detector: model card JSON")->needs(model);
  cmd->add_option_function<float>(
         "--detector-score", [&d](const float& s) { d.score = s; },
         "--detector: minimum score (default: the model card's \"score\", else 0.5)")
      ->needs(model);
  cmd->add_option("--detector-threads", d.threads, "--detector: images in parallel")
      ->capture_default_str()
      ->needs(model);
}

DetectRun runInlineDetector(const DetectorOptions& d, const std::vector<DetectImage>& images) {
  DetectRun run = detectImages(d, images, terminalProgress("detect"));
  size_t boxes = 0;
  for (const auto& [key, dets] : run.detections.images) boxes += dets.size();
  std::cout << "detect: " << images.size() << " images, " << boxes << " boxes, median "
            << run.medianMs() << " ms per image, " << run.wall_seconds << " s\n";
  return run;
}

CLI::Option* addSeedOption(CLI::App* cmd, std::initializer_list<uint64_t*> seeds,
                           const std::string& help) {
  const std::vector<uint64_t*> all(seeds);
  return cmd
      ->add_option_function<uint64_t>(
          "--seed",
          [all](const uint64_t& seed) {
            for (uint64_t* s : all) *s = seed;
          },
          help)
      ->default_str(std::to_string(*all.front()));
}

std::function<void(size_t, size_t)> terminalProgress(const std::string& label) {
  if (!isatty(fileno(stderr))) return {};
  return [label](size_t done, size_t total) {
    std::fprintf(stderr, "\r%s %zu/%zu", label.c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

std::function<void(const std::string&, size_t, size_t)> stageProgress(const std::string& prefix) {
  auto bars = std::make_shared<std::map<std::string, std::function<void(size_t, size_t)>>>();
  return [bars, prefix](const std::string& stage, size_t done, size_t total) {
    auto it = bars->find(stage);
    if (it == bars->end()) it = bars->emplace(stage, terminalProgress(prefix + ": " + stage)).first;
    if (it->second) it->second(done, total);
  };
}

}  // namespace semloc::cli
