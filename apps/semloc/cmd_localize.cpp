// `semloc localize`: relocalizes every frame of a sequence against a sparse map.
#include <iostream>
#include <memory>

#include "commands.h"
#include "semloc/io/dataset.h"
#include "semloc/localization/sequence_localizer.h"
#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/util/error.h"

namespace semloc::cli {

namespace {

struct LocalizeArgs {
  std::string map, sequence, detections, out, mode = "semantic";
  int threads = 1, candidates = 20, early_break = 100, min_inliers = 10, fallback_inliers = 20;
  int ransac_iterations = 1000;
  double ratio = 0.7, inlier_px = 3.0, neighbourhood_m = 1.0, neighbourhood_deg = 40;
  double fallback_agreement = 0.5;
  bool essential = false, no_refine = false, force = false;
  uint64_t seed = 0;
};

void runLocalize(const LocalizeArgs& a) {
  LocalizerOptions o;
  o.mode = localizationModeFromName(a.mode);
  o.candidates = a.candidates;
  o.matcher.ratio = a.ratio;
  o.early_break_landmarks = a.early_break;
  o.essential_check = a.essential;
  o.neighbourhood_m = a.neighbourhood_m;
  o.neighbourhood_deg = a.neighbourhood_deg;
  o.ransac.inlier_px = a.inlier_px;
  o.ransac.max_iterations = a.ransac_iterations;
  o.ransac.refine = !a.no_refine;
  o.min_inliers = a.min_inliers;
  o.fallback_inliers = a.fallback_inliers;
  o.fallback_agreement = a.fallback_agreement;
  o.seed = a.seed;
  o.matcher.seed = a.seed;
  o.force_extractor = a.force;
  o.Check();
  const SparseMap map = loadMap(a.map);
  SequenceReadOptions ro;
  ro.detections_file = a.detections.empty() ? "detections.json" : "";
  const SequenceData seq = readSequence(a.sequence, ro);
  std::optional<DetectionSet> dets;
  if (!a.detections.empty())
    dets = loadDetections(a.detections, &map.classes);
  else if (seq.detections)
    dets = seq.detections;
  if (!dets && o.mode != LocalizationMode::kBaseline)
    std::cerr << "semloc localize: warning: no detections; mode " << a.mode << " sees no boxes\n";
  const Localizer localizer(map, o);
  const SequenceLocalization s = localizeSequence(localizer, seq, dets ? &*dets : nullptr,
                                                  a.threads, terminalProgress("localize"));
  nlohmann::json settings = o.toJson();
  settings["map"] = a.map;
  settings["sequence"] = a.sequence;
  settings["detections"] = a.detections.empty() ? "(sequence's)" : a.detections;
  settings["threads"] = a.threads;
  writeLocalization(a.out, s, settings);
  const LocalizationSummary sum = summarize(s);
  std::cout << "semloc localize " << a.mode << ": " << sum.localized << "/" << sum.frames
            << " frames localized in " << s.wall_seconds << " s\n";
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
  cmd->add_option("--detections", a->detections,
                  "Detections JSON (default SEQUENCE/detections.json when present)");
  cmd->add_option("--mode", a->mode, "baseline | semantic | semantic-fallback | exclude-movable")
      ->check(CLI::IsMember(localizationModeNames()))
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Worker threads over frames (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder (trajectory.txt, frames.csv, summary.json)")
      ->required();
  cmd->add_option("--candidates", a->candidates, "Vocabulary-tree candidates")
      ->capture_default_str();
  cmd->add_option("--ratio", a->ratio, "Ratio-test threshold")->capture_default_str();
  cmd->add_option("--early-break", a->early_break,
                  "Stop matching candidates after this many landmarks (0 = off)")
      ->capture_default_str();
  cmd->add_option("--neighbourhood-m", a->neighbourhood_m,
                  "Candidates within this distance of the best-scored one (0 = all, Astrobee)")
      ->capture_default_str();
  cmd->add_option("--neighbourhood-deg", a->neighbourhood_deg,
                  "... and optical axes within this angle (degrees)")
      ->capture_default_str();
  cmd->add_flag("--essential-check", a->essential,
                "Per candidate: keep only matches consistent with an essential matrix");
  cmd->add_option("--inlier-px", a->inlier_px, "RANSAC inlier bound (pixels)")
      ->capture_default_str();
  cmd->add_option("--ransac-iterations", a->ransac_iterations, "RANSAC samples at most")
      ->capture_default_str();
  cmd->add_flag("--no-refine", a->no_refine, "Skip the pose refinement");
  cmd->add_option("--min-inliers", a->min_inliers, "Inliers needed for success")
      ->capture_default_str();
  cmd->add_option("--fallback-inliers", a->fallback_inliers,
                  "semantic-fallback: accept the semantic pose at this many inliers")
      ->capture_default_str();
  cmd->add_option("--fallback-agreement", a->fallback_agreement,
                  "semantic-fallback: a semantic pose with enough inliers stands when it explains "
                  "this share of the union pose's support (0 = off)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of every random choice")->capture_default_str();
  cmd->add_flag("--force", a->force, "Allow extractor settings other than the map's");
  cmd->callback([a] { runLocalize(*a); });
}

}  // namespace semloc::cli
