// `semloc map build | info | prune` and `semloc vocab train`.
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <tuple>

#include "commands.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_file.h"
#include "semloc/map/map_ops.h"
#include "semloc/map/sparse_map.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc::cli {

namespace {

// The command's inputs and outputs; the builder's settings are MapBuildOptions' own fields, with
// the paper's extractor (surf, dynamic threshold) instead of the struct's sift.
struct BuildArgs {
  SequenceSource src;
  std::string out, vocabulary, log;
  MapBuildOptions o;
  DetectorOptions detector;  // --detector

  BuildArgs() { o.extractor = ExtractorOptions::surfDynamic(); }
};

std::pair<double, double> parseNoise(const std::string& s) {
  const auto comma = s.find(',');
  require(comma != std::string::npos, "--pose-noise needs CM,DEG (e.g. 2,0.5)");
  try {
    size_t n1 = 0, n2 = 0;
    const std::string a = s.substr(0, comma), b = s.substr(comma + 1);
    const double cm = std::stod(a, &n1), deg = std::stod(b, &n2);
    require(n1 == a.size() && n2 == b.size(), "--pose-noise needs CM,DEG");
    return {cm, deg};
  } catch (const std::logic_error&) {
    throw OptionError("--pose-noise needs two numbers CM,DEG, got '" + s + "'");
  }
}

void runBuild(const BuildArgs& a) {
  const MapBuildOptions& o = a.o;
  const SequenceSource& src = a.src;
  MapSequence seq = loadMapSequence(src);
  std::optional<DetectRun> detected;
  if (!a.detector.model.empty()) {  // the detector's boxes (and classes) replace any file's
    std::vector<DetectImage> images;
    for (const SequenceImage& im : seq.images) images.push_back({im.name, im.path});
    detected = runInlineDetector(a.detector, images);
    seq.detections = detected->detections;
    seq.detections_source = "detector " + a.detector.model.string();
  }
  std::optional<VocabularyTree> vocab;
  if (!a.vocabulary.empty()) vocab = loadVocabulary(a.vocabulary);
  MapBuildResult r = buildMap(seq, o, vocab ? &*vocab : nullptr, stageProgress("map build"));
  if (detected) {  // the inline detector is the build's first timed stage
    r.stats.timings.insert(r.stats.timings.begin(), {"detection", detected->wall_seconds});
    r.stats.total_seconds += detected->wall_seconds;
  }
  saveMap(a.out, r.map);
  std::ostringstream log;
  log << "semloc map build " << a.src.dir.string() << " -> " << a.out << "\n"
      << "camera " << (seq.camera_source.empty() ? "(given)" : seq.camera_source) << ", detections "
      << (seq.detections_source.empty() ? "(none)" : seq.detections_source) << "\n";
  log << r.stats.toText();
  std::cout << log.str();
  const std::string log_path = a.log.empty() ? a.out + ".log.json" : a.log;
  nlohmann::json j = {{"options", o.toJson()}, {"stats", r.stats.toJson()}, {"map", a.out}};
  if (detected)
    j["detection"] = {{"detector", detected->detections.meta},
                      {"images", detected->ms.size()},
                      {"ms_per_image_median", detected->medianMs()},
                      {"seconds", detected->wall_seconds}};
  writeFileAtomic(log_path, j.dump(2) + "\n");
  std::cout << "wrote " << a.out << " (" << std::filesystem::file_size(a.out) << " bytes), "
            << log_path << "\n";
}

}  // namespace

namespace {

// map build's inputs, extractor and seeds; returns the extractor options' finishing step.
std::function<void()> addBuildInputs(CLI::App* build, BuildArgs& args) {
  BuildArgs* b = &args;
  MapBuildOptions& o = b->o;
  build
      ->add_option(
          "SEQUENCE_DIR", b->src.dir,
          "Sequence folder (gray.txt, groundtruth.txt, undistorted_calib.txt, detections.json)")
      ->required();
  build->add_option("-o,--out", b->out, "Map file to write")->required();
  build
      ->add_option(
          "--keep", o.keep,
          "all | static (features detected only inside static-class boxes; static landmarks)")
      ->check(CLI::IsMember({"all", "static"}))
      ->capture_default_str();
  auto finish_extractor = addExtractorOptions(build, o.extractor.name, o.extractor.dynamic_min,
                                              o.extractor.dynamic_max);
  build
      ->add_option("--max-features", o.extractor.max_features,
                   "Keep the N best keypoints (0 = extractor default)")
      ->capture_default_str();
  build
      ->add_option("--threshold", o.extractor.threshold,
                   "Detector threshold (< 0 = extractor default)")
      ->capture_default_str();
  auto* detections = addPathOption(build, "--detections", b->src.detections,
                                   "Detections JSON (default SEQUENCE_DIR/detections.json)");
  addDetectorOptions(build, b->detector, detections);
  addPathOption(build, "--images", b->src.images,
                "Image folder or list (instead of SEQUENCE_DIR/gray.txt)");
  addPathOption(build, "--poses", b->src.poses, "Pose file (default SEQUENCE_DIR/groundtruth.txt)");
  addPathOption(build, "--camera", b->src.camera,
                "Camera file (default: calibration found beside the images)");
  build->add_option_function<std::string>(
      "--pose-noise",
      [&o](const std::string& s) { std::tie(o.pose_noise_cm, o.pose_noise_deg) = parseNoise(s); },
      "CM,DEG: perturb the survey poses (per axis, seeded)");
  addSeedOption(build, {&o.seed, &o.matcher.seed, &o.vocabulary.seed},
                "Seed of every random choice");
  auto finish_model = addModelOption(build, o.extractor.model, o.extractor.name, &o.matcher);
  return [finish_extractor, finish_model] {
    finish_extractor();
    finish_model();
  };
}

// map build's vocabulary, matching, triangulation, keyframe and bundle-adjustment settings.
void addBuildTuning(CLI::App* build, BuildArgs& args) {
  BuildArgs* b = &args;
  MapBuildOptions& o = b->o;
  build->add_option("--vocabulary", b->vocabulary,
                    "Vocabulary file to use instead of training one");
  build->add_option("--branching", o.vocabulary.branching, "Vocabulary branching")
      ->capture_default_str();
  build->add_option("--depth", o.vocabulary.depth, "Vocabulary depth")->capture_default_str();
  build->add_option("--ratio", o.matcher.ratio, "Ratio-test threshold")->capture_default_str();
  build
      ->add_option("--epipolar-px", o.epipolar_threshold_px,
                   "Epipolar verification threshold (pixels)")
      ->capture_default_str();
  build
      ->add_option("--max-reproj-px", o.max_reprojection_error_px,
                   "Reprojection error threshold (pixels)")
      ->capture_default_str();
  build
      ->add_option("--min-angle-deg", o.min_triangulation_angle_deg,
                   "Minimum triangulation angle (degrees)")
      ->capture_default_str();
  build
      ->add_option("--keyframe-baseline", o.keyframe_min_baseline_m,
                   "Keyframe minimum baseline (m; 0 = every image)")
      ->capture_default_str();
  build
      ->add_option("--keyframe-rotation", o.keyframe_min_rotation_deg,
                   "Keyframe minimum rotation (deg)")
      ->capture_default_str();
  build->add_option("--temporal", o.temporal_neighbours, "Temporal neighbours matched on each side")
      ->capture_default_str();
  build->add_option("--retrieval", o.retrieval_candidates, "Retrieval candidates matched per frame")
      ->capture_default_str();
  build
      ->add_option("--threads", o.threads,
                   "Worker threads for features and matching (0 = all cores; same map for any)")
      ->capture_default_str();
  build->add_flag("--full-ba", o.bundle.refine_poses,
                  "Full bundle adjustment (poses too, robust loss)");
  build->add_option("--loss", o.bundle.loss, "Bundle adjustment loss: none | huber | cauchy")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->capture_default_str();
}

void registerMapBuild(CLI::App* map_cmd) {
  auto b = std::make_shared<BuildArgs>();
  auto* build =
      map_cmd->add_subcommand("build", "Build a sparse map from a sequence with known poses");
  const auto finish_extractor = addBuildInputs(build, *b);
  addBuildTuning(build, *b);
  build->add_option("--log", b->log, "Build log JSON (default MAP.log.json)");
  build->callback([b, finish_extractor] {
    finish_extractor();
    // --full-ba is robust: with --loss none it takes huber.
    if (b->o.bundle.refine_poses && b->o.bundle.loss == "none") b->o.bundle.loss = "huber";
    runBuild(*b);
  });
}

void registerMapInfo(CLI::App* map_cmd) {
  auto info_path = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  auto* info = map_cmd->add_subcommand("info", "Frames, landmarks, classes and bytes of a map");
  info->add_option("MAP", *info_path, "Map file")->required();
  info->add_flag("--json", *info_json, "Print JSON");
  info->callback([info_path, info_json] {
    const SparseMap m = loadMap(*info_path);
    if (*info_json) {
      std::cout << mapInfo(m).dump(2) << "\n";
    } else {
      std::cout << *info_path << "\n" << mapInfoText(m);
    }
  });
}

void registerMapPrune(CLI::App* map_cmd) {
  struct PruneArgs {
    std::string in, out, keep = "static";
  };
  auto p = std::make_shared<PruneArgs>();
  auto* prune =
      map_cmd->add_subcommand("prune", "Derive the semantic (static) map from a full one");
  prune->add_option("MAP", p->in, "Map file")->required();
  prune->add_option("--keep", p->keep, "static | movable")
      ->check(CLI::IsMember({"static", "movable"}))
      ->capture_default_str();
  prune->add_option("-o,--out", p->out, "Map file to write")->required();
  prune->callback([p] {
    const SparseMap m = loadMap(p->in);
    const LabelSet mask = p->keep == "static" ? m.classes.staticMask() : m.classes.movableMask();
    const SparseMap out = pruneMap(m, mask, p->keep);
    saveMap(p->out, out);
    std::cout << "kept " << out.landmarks.size() << " of " << m.landmarks.size()
              << " landmarks; wrote " << p->out << " (" << std::filesystem::file_size(p->out)
              << " bytes)\n";
  });
}

void registerVocabTrain(CLI::App& app) {
  struct VocabArgs {
    std::string map, out;
    VocabularyOptions o;
  };
  auto v = std::make_shared<VocabArgs>();
  auto* vocab = app.add_subcommand("vocab", "Vocabulary trees");
  vocab->require_subcommand(1);
  auto* train = vocab->add_subcommand("train", "Train a vocabulary on a map's descriptors");
  train->add_option("MAP", v->map, "Map file")->required();
  train->add_option("-o,--out", v->out, "Vocabulary file to write")->required();
  train->add_option("--branching", v->o.branching, "Branching")->capture_default_str();
  train->add_option("--depth", v->o.depth, "Depth")->capture_default_str();
  train->add_option("--seed", v->o.seed, "Seed")->capture_default_str();
  train->callback([v] {
    const SparseMap m = loadMap(v->map);
    std::vector<cv::Mat> d;
    for (const auto& f : m.frames) d.push_back(f.descriptors);
    const VocabularyTree t = VocabularyTree::train(
        d, m.binaryDescriptors() ? DescriptorType::kBinary : DescriptorType::kFloat, v->o);
    saveVocabulary(v->out, t);
    std::cout << "vocabulary of " << t.numWords() << " words from " << t.trainingDescriptors()
              << " descriptors; wrote " << v->out << "\n";
  });
}

}  // namespace

void registerMap(CLI::App& app) {
  auto* map_cmd =
      app.add_subcommand("map", "Sparse maps: build, info, prune, label, import and export");
  map_cmd->require_subcommand(1);
  registerMapBuild(map_cmd);
  registerMapInfo(map_cmd);
  registerMapPrune(map_cmd);
  registerMapIo(map_cmd);
  registerMapAstrobee(map_cmd);
  registerVocabTrain(app);
}

}  // namespace semloc::cli
