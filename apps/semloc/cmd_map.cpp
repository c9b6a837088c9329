// `semloc map build | info | prune` and `semloc vocab train`.
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "commands.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_file.h"
#include "semloc/map/map_ops.h"
#include "semloc/map/sparse_map.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc::cli {

namespace {

struct BuildArgs {
  std::string sequence, out, keep = "all", features = "sift", detections, images, poses, camera;
  std::string pose_noise, vocabulary, log, dynamic;
  double threshold = -1;
  int max_features = 0;
  uint64_t seed = 0;
  double ratio = 0.8;
  double epipolar_px = 2.0, max_reproj_px = 3.0, min_angle_deg = 1.5;
  double kf_baseline = 0, kf_rotation = 0;
  int temporal = 3, retrieval = 5, branching = 10, depth = 4;
  int threads = 0;
  bool full_ba = false;
  std::string loss = "huber";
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

BuildProgress stageProgress() {
  auto bars = std::make_shared<std::map<std::string, std::function<void(size_t, size_t)>>>();
  return [bars](const std::string& stage, size_t done, size_t total) {
    auto it = bars->find(stage);
    if (it == bars->end()) it = bars->emplace(stage, terminalProgress("map build: " + stage)).first;
    if (it->second) it->second(done, total);
  };
}

void runBuild(const BuildArgs& a) {
  SequenceSource src;
  src.dir = a.sequence;
  if (!a.images.empty()) src.images = a.images;
  if (!a.poses.empty()) src.poses = a.poses;
  if (!a.camera.empty()) src.camera = a.camera;
  if (!a.detections.empty()) src.detections = a.detections;
  MapBuildOptions o;
  o.extractor.name = a.features;
  o.extractor.max_features = a.max_features;
  o.extractor.threshold = a.threshold;
  if (!a.dynamic.empty()) parseDynamic(a.dynamic, &o.extractor);
  o.matcher.ratio = a.ratio;
  o.matcher.seed = a.seed;
  o.keep = a.keep;
  o.seed = a.seed;
  o.vocabulary.seed = a.seed;
  o.vocabulary.branching = a.branching;
  o.vocabulary.depth = a.depth;
  o.epipolar_threshold_px = a.epipolar_px;
  o.max_reprojection_error_px = a.max_reproj_px;
  o.min_triangulation_angle_deg = a.min_angle_deg;
  o.keyframe_min_baseline_m = a.kf_baseline;
  o.keyframe_min_rotation_deg = a.kf_rotation;
  o.temporal_neighbours = a.temporal;
  o.retrieval_candidates = a.retrieval;
  o.threads = a.threads;
  o.bundle.refine_poses = a.full_ba;
  o.bundle.loss = a.loss;
  if (a.full_ba && a.loss == "none") o.bundle.loss = "huber";
  if (!a.pose_noise.empty()) std::tie(o.pose_noise_cm, o.pose_noise_deg) = parseNoise(a.pose_noise);
  o.Check();
  const MapSequence seq = loadMapSequence(src);
  std::optional<VocabularyTree> vocab;
  if (!a.vocabulary.empty()) vocab = loadVocabulary(a.vocabulary);
  const MapBuildResult r = buildMap(seq, o, vocab ? &*vocab : nullptr, stageProgress());
  saveMap(a.out, r.map);
  std::ostringstream log;
  log << "semloc map build " << a.sequence << " -> " << a.out << "\n"
      << "camera " << (seq.camera_source.empty() ? "(given)" : seq.camera_source) << ", detections "
      << (seq.detections_source.empty() ? "(none)" : seq.detections_source) << "\n"
      << r.stats.toText();
  std::cout << log.str();
  const std::string log_path = a.log.empty() ? a.out + ".log.json" : a.log;
  nlohmann::json j = {{"options", o.toJson()}, {"stats", r.stats.toJson()}, {"map", a.out}};
  writeFileAtomic(log_path, j.dump(2) + "\n");
  std::cout << "wrote " << a.out << " (" << std::filesystem::file_size(a.out) << " bytes), "
            << log_path << "\n";
}

}  // namespace

void registerMap(CLI::App& app) {
  auto* map_cmd = app.add_subcommand("map", "Sparse maps: build, info, prune");
  map_cmd->require_subcommand(1);

  auto b = std::make_shared<BuildArgs>();
  auto* build =
      map_cmd->add_subcommand("build", "Build a sparse map from a sequence with known poses");
  build
      ->add_option(
          "SEQUENCE_DIR", b->sequence,
          "Sequence folder (gray.txt, groundtruth.txt, undistorted_calib.txt, detections.json)")
      ->required();
  build->add_option("-o,--out", b->out, "Map file to write")->required();
  build
      ->add_option(
          "--keep", b->keep,
          "all | static (features detected only inside static-class boxes; static landmarks)")
      ->check(CLI::IsMember({"all", "static"}))
      ->capture_default_str();
  build->add_option("--features", b->features, "Feature extractor (sift | orb | akaze | surf)")
      ->capture_default_str();
  build
      ->add_option("--max-features", b->max_features,
                   "Keep the N best keypoints (0 = extractor default)")
      ->capture_default_str();
  build->add_option("--threshold", b->threshold, "Detector threshold (< 0 = extractor default)")
      ->capture_default_str();
  build->add_option("--dynamic", b->dynamic,
                    "MIN:MAX dynamic threshold (surf): keep the count in [MIN, MAX]");
  build->add_option("--detections", b->detections,
                    "Detections JSON (default SEQUENCE_DIR/detections.json)");
  build->add_option("--images", b->images,
                    "Image folder or list (instead of SEQUENCE_DIR/gray.txt)");
  build->add_option("--poses", b->poses, "Pose file (default SEQUENCE_DIR/groundtruth.txt)");
  build->add_option("--camera", b->camera,
                    "Camera file (default: calibration found beside the images)");
  build->add_option("--pose-noise", b->pose_noise,
                    "CM,DEG: perturb the survey poses (per axis, seeded)");
  build->add_option("--seed", b->seed, "Seed of every random choice")->capture_default_str();
  build->add_option("--vocabulary", b->vocabulary,
                    "Vocabulary file to use instead of training one");
  build->add_option("--branching", b->branching, "Vocabulary branching")->capture_default_str();
  build->add_option("--depth", b->depth, "Vocabulary depth")->capture_default_str();
  build->add_option("--ratio", b->ratio, "Ratio-test threshold")->capture_default_str();
  build->add_option("--epipolar-px", b->epipolar_px, "Epipolar verification threshold (pixels)")
      ->capture_default_str();
  build->add_option("--max-reproj-px", b->max_reproj_px, "Reprojection error threshold (pixels)")
      ->capture_default_str();
  build->add_option("--min-angle-deg", b->min_angle_deg, "Minimum triangulation angle (degrees)")
      ->capture_default_str();
  build
      ->add_option("--keyframe-baseline", b->kf_baseline,
                   "Keyframe minimum baseline (m; 0 = every image)")
      ->capture_default_str();
  build->add_option("--keyframe-rotation", b->kf_rotation, "Keyframe minimum rotation (deg)")
      ->capture_default_str();
  build->add_option("--temporal", b->temporal, "Temporal neighbours matched on each side")
      ->capture_default_str();
  build->add_option("--retrieval", b->retrieval, "Retrieval candidates matched per frame")
      ->capture_default_str();
  build
      ->add_option("--threads", b->threads,
                   "Worker threads for features and matching (0 = all cores; same map for any)")
      ->capture_default_str();
  build->add_flag("--full-ba", b->full_ba, "Full bundle adjustment (poses too, robust loss)");
  build->add_option("--loss", b->loss, "Bundle adjustment loss: none | huber | cauchy")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->capture_default_str();
  build->add_option("--log", b->log, "Build log JSON (default MAP.log.json)");
  build->callback([b] { runBuild(*b); });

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
    const uint64_t mask = p->keep == "static" ? m.classes.staticMask() : m.classes.movableMask();
    const SparseMap out = pruneMap(m, mask, p->keep);
    saveMap(p->out, out);
    std::cout << "kept " << out.landmarks.size() << " of " << m.landmarks.size()
              << " landmarks; wrote " << p->out << " (" << std::filesystem::file_size(p->out)
              << " bytes)\n";
  });

  struct VocabArgs {
    std::string map, out;
    int branching = 10, depth = 4;
    uint64_t seed = 0;
  };
  auto v = std::make_shared<VocabArgs>();
  auto* vocab = app.add_subcommand("vocab", "Vocabulary trees");
  vocab->require_subcommand(1);
  auto* train = vocab->add_subcommand("train", "Train a vocabulary on a map's descriptors");
  train->add_option("MAP", v->map, "Map file")->required();
  train->add_option("-o,--out", v->out, "Vocabulary file to write")->required();
  train->add_option("--branching", v->branching, "Branching")->capture_default_str();
  train->add_option("--depth", v->depth, "Depth")->capture_default_str();
  train->add_option("--seed", v->seed, "Seed")->capture_default_str();
  train->callback([v] {
    const SparseMap m = loadMap(v->map);
    std::vector<cv::Mat> d;
    for (const auto& f : m.frames) d.push_back(f.descriptors);
    VocabularyOptions o;
    o.branching = v->branching;
    o.depth = v->depth;
    o.seed = v->seed;
    const VocabularyTree t = VocabularyTree::train(
        d, m.binaryDescriptors() ? DescriptorType::kBinary : DescriptorType::kFloat, o);
    saveVocabulary(v->out, t);
    std::cout << "vocabulary of " << t.numWords() << " words from " << t.trainingDescriptors()
              << " descriptors; wrote " << v->out << "\n";
  });
}

}  // namespace semloc::cli
