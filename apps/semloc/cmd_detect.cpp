// semloc detect: run an ONNX object detector over images, write a detections file.
#include <iostream>
#include <memory>
#include <opencv2/core/utility.hpp>

#include "commands.h"
#include "semloc/detection/detect_images.h"

namespace semloc::cli {

namespace {

struct DetectArgs {
  std::filesystem::path images, out;
  DetectorOptions o;
};

void runDetect(const DetectArgs& a) {
  a.o.Check();
  const std::vector<DetectImage> images = listDetectImages(a.images);
  // Parallelism is over images (one network per worker), so each network runs on one core.
  cv::setNumThreads(1);
  const DetectRun run = detectImages(a.o, images, terminalProgress("detect"));
  const DetectionSet& set = run.detections;
  const double s = run.wall_seconds;
  size_t boxes = 0;
  for (const auto& [key, dets] : set.images) boxes += dets.size();
  saveDetections(a.out, set);
  std::cout << "images " << images.size() << ", boxes " << boxes << " (" << set.classes.size()
            << " classes), " << s << " s (" << (s > 0 ? images.size() / s : 0.0)
            << " images/s with " << a.o.threads << " threads; median " << run.medianMs()
            << " ms per image)\n"
            << "wrote " << a.out.string() << "\n";
}

}  // namespace

void registerDetect(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  auto* cmd = app.add_subcommand(
      "detect", "Run an ONNX object detector (OpenCV dnn) over images; write detections JSON");
  DetectorOptions& o = args->o;
  cmd->add_option("--model", o.model, "ONNX model (a bare name is looked up in $SEMLOC_MODELS)")
      ->required();
  addPathOption(cmd, "--card", o.card,
                "Model card JSON (default: <model stem>.json beside the model or in "
                "$SEMLOC_MODELS)");
  addPathOption(cmd, "--classes", o.classes,
                "Class set JSON replacing the card's names / static flags (same count)");
  cmd->add_option("--images", args->images,
                  "Sequence folder (gray/, gray_raw/), image folder, or a list file of paths")
      ->required();
  cmd->add_option("--out", args->out, "Detections JSON to write")->required();
  cmd->add_option_function<float>(
      "--score", [&o](const float& s) { o.score = s; },
      "Minimum score (default: the model card's \"score\", else 0.5)");
  cmd->add_option("--nms", o.nms, "NMS IoU threshold")->capture_default_str();
  cmd->add_flag("--class-agnostic", o.class_agnostic, "NMS over all classes (default: per class)");
  cmd->add_option("--threads", o.threads, "Images in parallel (one network each)")
      ->capture_default_str();
  cmd->callback([args] { runDetect(*args); });
}

}  // namespace semloc::cli
