// `semloc localize`: relocalizes every frame of a sequence against a sparse map.
#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/io/dataset.h"
#include "semloc/localization/localizer.h"
#include "semloc/localization/sequence_localizer.h"
#include "semloc/map/astrobee_map.h"
#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/util/error.h"

namespace semloc::cli {

namespace {

// The command's inputs and outputs; the localizer's settings are LocalizerOptions' own fields.
struct LocalizeArgs {
  std::string map, sequence, detections, out;
  std::string image_folder = "gray";  // --image-folder
  int threads = 1;
  bool ratio_given = false;
  LocalizerOptions o;
  DetectorOptions detector;  // --detector
};

void runLocalize(LocalizeArgs& a) {
  // Only the keypoints with landmarks: localization reads no others (same results, less memory).
  MapLoadOptions load;
  load.landmark_keypoints_only = true;
  SparseMap map = loadMap(a.map, load);
  requireReproducibleFeatures(map, a.map);
  if (const int he = astrobeeHistogramEqualization(map); he > 0)
    std::cerr << "semloc localize: warning: " << a.map << " comes from an Astrobee map built "
              << (he == 2 ? "with unknown histogram equalization" : "on histogram-equalized images")
              << "; semloc extracts the query features from the images as they are\n";
  // A learned map's features are matched by mutual nearest neighbours (with --ratio if given).
  if (map.extractor.learned()) {
    if (!a.ratio_given) a.o.matcher.ratio = MatcherOptions::mutualNearest().ratio;
    a.o.matcher.mutual = true;
  }
  const LocalizerOptions& o = a.o;
  SequenceReadOptions ro;
  ro.image_folder = a.image_folder;
  ro.detections_file = a.detections.empty() ? "detections.json" : "";
  const SequenceData seq = readSequence(a.sequence, ro);
  std::optional<DetectionSet> dets;
  std::optional<DetectRun> detected;
  std::vector<DetectImage> gray;
  if (!a.detector.model.empty()) {
    // The sequence's undistorted images, in the map's classes (by name).
    for (const DetectImage& im : listDetectImages(a.sequence))
      if (im.key.rfind("gray/", 0) == 0) gray.push_back(im);
    detected = runInlineDetector(a.detector, gray);
    dets = toClassSet(detected->detections, map.classes);
  } else if (!a.detections.empty())
    dets = loadDetections(a.detections, &map.classes);
  else if (seq.detections)
    dets = seq.detections;
  if (!dets && o.mode != LocalizationMode::kBaseline)
    std::cerr << "semloc localize: warning: no detections; mode " << localizationModeName(o.mode)
              << " sees no boxes\n";
  // The indexes keep their own copies of the descriptors; the map's are released as they are
  // built (same results, less memory).
  const Localizer localizer(map, o, ReleaseMapDescriptors{});
  SequenceLocalization s = localizeSequence(localizer, seq, dets ? &*dets : nullptr, a.threads,
                                            terminalProgress("localize"));
  if (detected) {  // detection is a timed stage of each frame (frames.csv ms_detection)
    std::vector<std::pair<std::string, double>> ms;
    for (size_t i = 0; i < gray.size() && i < detected->ms.size(); ++i)
      ms.emplace_back(gray[i].key, detected->ms[i]);
    s.setDetectionTimes(ms);
  }
  nlohmann::json settings = o.toJson();
  settings["map"] = a.map;
  settings["sequence"] = a.sequence;
  settings["detections"] = a.detections.empty() ? "(sequence's)" : a.detections;
  if (detected)
    settings["detections"] = {{"detector", detected->detections.meta},
                              {"ms_per_image_median", detected->medianMs()},
                              {"seconds", detected->wall_seconds}};
  settings["threads"] = a.threads;
  writeLocalization(a.out, s, settings);
  const LocalizationSummary sum = summarize(s);
  std::cout << "semloc localize " << localizationModeName(o.mode) << ": " << sum.localized << "/"
            << sum.frames << " frames localized in " << s.wall_seconds << " s\n";
  if (sum.with_groundtruth > 0) std::cout << sum.toText();
  std::cout << "wrote " << a.out << "/trajectory.txt, frames.csv, summary.json\n";
}

}  // namespace

void registerLocalize(CLI::App& app) {
  auto a = std::make_shared<LocalizeArgs>();
  auto* cmd = app.add_subcommand(
      "localize", "Relocalize a sequence's frames against a sparse map (P3P RANSAC)");
  cmd->add_option("--map", a->map, "Map file (semloc map build)")->required();
  cmd->add_option("--sequence", a->sequence,
                  "Sequence folder (gray.txt, gray/, groundtruth.txt optional)")
      ->required();
  cmd->add_option("--image-folder", a->image_folder,
                  "The sequence's images: gray (undistorted) or gray_raw (as the camera sees: for "
                  "maps of the raw camera, e.g. Astrobee's nav_cam maps)")
      ->check(CLI::IsMember({"gray", "gray_raw"}))
      ->capture_default_str();
  auto* detections =
      cmd->add_option("--detections", a->detections,
                      "Detections JSON (default SEQUENCE/detections.json when present)");
  addDetectorOptions(cmd, a->detector, detections);
  LocalizerOptions& o = a->o;
  cmd->add_option_function<std::string>(
         "--mode", [&o](const std::string& m) { o.mode = localizationModeFromName(m); },
         joinList(localizationModeNames(), " | "))
      ->check(CLI::IsMember(localizationModeNames()))
      ->default_str(localizationModeName(o.mode));
  cmd->add_option("--threads", a->threads, "Worker threads over frames (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder (trajectory.txt, frames.csv, summary.json)")
      ->required();
  cmd->add_option("--candidates", o.candidates, "Vocabulary-tree candidates")
      ->capture_default_str();
  auto* ratio = cmd->add_option("--ratio", o.matcher.ratio,
                                "Ratio-test threshold (xfeat maps: mutual nearest neighbours, "
                                "no ratio test unless given)")
                    ->capture_default_str();
  cmd->add_option("--model", o.model,
                  "xfeat maps: the ONNX model file (default: the model search, $SEMLOC_MODELS)");
  cmd->add_option("--early-break", o.early_break_landmarks,
                  "Stop matching candidates after this many landmarks (0 = off)")
      ->capture_default_str();
  cmd->add_option("--neighbourhood-m", o.neighbourhood_m,
                  "Candidates within this distance of the best-scored one (0 = all, Astrobee)")
      ->capture_default_str();
  cmd->add_option("--neighbourhood-deg", o.neighbourhood_deg,
                  "... and optical axes within this angle (degrees)")
      ->capture_default_str();
  cmd->add_flag("--per-class-ratio,!--pooled-ratio", o.per_class_ratio,
                "Semantic modes: ratio test within each class (the paper's), or one pooled over "
                "every static landmark")
      ->capture_default_str();
  cmd->add_flag("--movable-landmarks,!--non-movable-landmarks", o.movable_landmarks,
                "exclude-movable and the fallback's additions: match every landmark, or only "
                "landmarks of no movable class (the default)")
      ->capture_default_str();
  cmd->add_flag("--brute-force,!--flann", o.matcher.brute_force,
                "Float descriptors: exact nearest neighbours instead of FLANN's kd-trees (about "
                "4x faster matching on semloc's maps of a few hundred landmarks per frame; "
                "results differ slightly; docs/RESULTS.md)")
      ->capture_default_str();
  cmd->add_flag("--essential-check", o.essential_check,
                "Per candidate: keep only matches consistent with an essential matrix");
  cmd->add_option("--inlier-px", o.ransac.inlier_px, "RANSAC inlier bound (pixels)")
      ->capture_default_str();
  cmd->add_option("--ransac-iterations", o.ransac.max_iterations, "RANSAC samples at most")
      ->capture_default_str();
  cmd->add_flag_callback(
      "--no-refine", [&o] { o.ransac.refine = false; }, "Skip the pose refinement");
  cmd->add_option("--min-inliers", o.min_inliers, "Inliers needed for success")
      ->capture_default_str();
  cmd->add_option("--fallback-inliers", o.fallback_inliers,
                  "semantic-fallback: the semantic-weighted pose stands at this many inliers; "
                  "below, the baseline's attempt runs too and the pose with more inliers is taken")
      ->capture_default_str();
  cmd->add_option("--static-weight", o.prior.static_weight,
                  "Weighted modes: weight of a match of a static class on both sides")
      ->capture_default_str();
  cmd->add_option("--unlabelled-weight", o.prior.unlabelled_weight,
                  "Weighted modes: weight of a match with an unlabelled keypoint or landmark")
      ->capture_default_str();
  cmd->add_option("--inconsistent-weight", o.prior.inconsistent_weight,
                  "Weighted modes: weight of a match between different static classes")
      ->capture_default_str();
  cmd->add_option("--movable-weight", o.prior.movable_weight,
                  "Weighted modes: weight of a match in a movable box or on a movable landmark")
      ->capture_default_str();
  cmd->add_option("--max-movable-share", o.prior.max_movable_share,
                  "Weighted modes: reject a pose more than this share of whose inliers are "
                  "movable (negative evidence; 1 = off)")
      ->capture_default_str();
  cmd->add_option("--retrieval-movable-weight", o.prior.retrieval_movable_weight,
                  "Weighted modes: weight of the words of keypoints in movable boxes in "
                  "retrieval (0 = left out)")
      ->capture_default_str();
  addSeedOption(cmd, {&o.seed, &o.matcher.seed}, "Seed of every random choice");
  cmd->add_flag("--force", o.force_extractor, "Allow extractor settings other than the map's");
  cmd->callback([a, ratio] {
    a->ratio_given = ratio->count() > 0;
    runLocalize(*a);
  });
}

}  // namespace semloc::cli
