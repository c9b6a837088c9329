#include "semloc/pipeline/demo_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "semloc/io/image.h"
#include "semloc/io/trajectory.h"
#include "semloc/pipeline/learned_rows.h"
#include "semloc/report/html_report.h"
#include "semloc/util/random.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

std::string percent(double rate) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * rate << "%";
  return s.str();
}

std::string scalar(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return "?";
  const auto& v = j[key];
  return v.is_string() ? v.get<std::string>() : v.dump();
}

}  // namespace

// The per-frame seed localizeSequence uses (util/random.h's mixSeed; synth_options.h declares
// another overload with defaulted arguments, hence the explicit pick).
uint64_t frameSeed(uint64_t seed, size_t frame) {
  constexpr uint64_t (*mix)(uint64_t, uint64_t) = &mixSeed;
  return mix(seed, static_cast<uint64_t>(frame));
}

LocalizerOptions demoLocalizerOptions(uint64_t seed, const std::string& mode, bool learned) {
  LocalizerOptions lo;
  lo.mode = localizationModeFromName(mode);
  lo.seed = seed;
  lo.matcher.seed = seed;
  if (learned) {
    lo.matcher.ratio = MatcherOptions::mutualNearest().ratio;
    lo.matcher.mutual = true;
  }
  return lo;
}

// The report's match pictures: for baseline and semantic, the best frame (within the bounds,
// most inliers) and the worst (the largest error among localized frames, else the frame with the
// most matches), re-localized with the matches kept (same seed as in the run).
std::vector<MatchFigureInput> demoMatchFigures(const std::vector<std::string>& modes, uint64_t seed,
                                               const SparseMap& full, const SparseMap& semantic,
                                               const fs::path& survey,
                                               const std::vector<SequenceData>& sequences,
                                               const std::vector<DemoRun>& records) {
  std::vector<MatchFigureInput> out;
  const DetectionSet survey_dets = loadDetections(survey / "detections.json", &full.classes);
  for (const LocalizationMode which : {LocalizationMode::kBaseline, LocalizationMode::kSemantic}) {
    const std::string mode = localizationModeName(which);
    if (std::find(modes.begin(), modes.end(), mode) == modes.end()) continue;
    struct Pick {
      const DemoRun* run = nullptr;
      size_t frame = 0;
      double score = 0;
    } best, worst;
    for (const auto& r : records) {
      if (r.mode != mode) continue;
      for (size_t i = 0; i < r.result.frames.size(); ++i) {
        const auto& f = r.result.frames[i];
        const bool within =
            f.result.success && f.error_m >= 0 && f.error_m <= 0.3 && f.error_deg <= 5.0;
        if (within && (!best.run || f.result.inliers > best.score))
          best = {&r, i, static_cast<double>(f.result.inliers)};
        // Worst: a localized frame's error (metres + degrees / 10) dominates; otherwise the
        // unlocalized frame with the most matches.
        const double bad = f.result.success && f.error_m >= 0
                               ? 1e6 + f.error_m + f.error_deg / 10.0
                               : static_cast<double>(f.result.matches);
        const bool wrong = !within;
        if (wrong && (!worst.run || bad > worst.score)) worst = {&r, i, bad};
      }
    }
    const SparseMap& map = which == LocalizationMode::kSemantic ? semantic : full;
    LocalizerOptions lo = demoLocalizerOptions(seed, mode, map.extractor.learned());
    lo.keep_matches = true;
    const Localizer localizer(map, lo);
    for (const auto& [pick, label] : {std::pair{best, "best"}, std::pair{worst, "worst"}}) {
      if (!pick.run) continue;
      const SequenceData& seq = sequences.at(pick.run->sequence);
      const SequenceFrame& sf = seq.frames.at(pick.frame);
      const FrameLocalization& fl = pick.run->result.frames.at(pick.frame);
      const cv::Mat gray = loadGray(sf.image);
      static const std::vector<Detection> kNone;
      const auto& dets = seq.detections ? seq.detections->find(sf.key) : kNone;
      const LocalizationResult lr = localizer.localize(gray, dets, frameSeed(lo.seed, pick.frame));
      if (lr.best_frame < 0) continue;
      const MapFrame& mf = map.frames.at(static_cast<size_t>(lr.best_frame));
      MatchFigureInput m;
      std::ostringstream title;
      title << mode << ", " << label << ": " << seq.name << " " << fs::path(sf.key).stem().string()
            << " vs map " << fs::path(mf.name).stem().string();
      if (fl.error_m >= 0)
        title << std::fixed << std::setprecision(3) << ", error " << fl.error_m << " m / "
              << std::setprecision(2) << fl.error_deg << " deg";
      else
        title << ", not localized";
      m.title = title.str();
      m.query_gray = gray;
      m.query_keypoints = lr.query_keypoints;
      m.query_detections = dets;
      m.map_gray = loadGray(survey / mf.name);
      m.map_keypoints = mf.keypoints;
      m.map_detections = survey_dets.find(mf.name);
      m.classes = map.classes;
      for (const auto& c : lr.frame_matches) {
        m.matches.emplace_back(c.query, c.map_keypoint, 0.f);
        m.inliers.push_back(c.inlier ? 1 : 0);
      }
      out.push_back(std::move(m));
    }
  }
  return out;
}

std::string semanticVersusBaseline(const LocalizationRuns& runs) {
  std::ostringstream out;
  const std::string baseline = localizationModeName(LocalizationMode::kBaseline);
  for (const auto& mode : runs.modes) {
    if (mode == baseline) continue;
    std::vector<std::string> wins, losses, ties;
    for (const auto& seq : runs.sequences) {
      const RunEvaluation* b = runs.find(seq, baseline);
      const RunEvaluation* m = runs.find(seq, mode);
      if (!b || !m) continue;
      const double sb = b->eval.success_rate, sm = m->eval.success_rate;
      const std::string item = seq + " (" + percent(sm) + " vs " + percent(sb) +
                               ", confidently wrong " + std::to_string(m->confidently_wrong) +
                               " vs " + std::to_string(b->confidently_wrong) + ")";
      if (sm > sb + 1e-12)
        wins.push_back(item);
      else if (sm < sb - 1e-12)
        losses.push_back(item);
      else
        ties.push_back(item);
    }
    auto list = [](const std::vector<std::string>& v) {
      if (v.empty()) return std::string("none");
      std::string s;
      for (size_t i = 0; i < v.size(); ++i) s += (i ? "; " : "") + v[i];
      return s;
    };
    out << mode << " vs baseline (success rate within 0.3 m / 5 deg): better on " << wins.size()
        << " sequence(s): " << list(wins) << ". Worse on " << losses.size() << ": " << list(losses)
        << ". Equal on " << ties.size() << ": " << list(ties) << ".\n";
  }
  return out.str();
}

namespace {

// The inputs block: dataset, detections, extractor, maps, modes, command.
void addReportInputs(HtmlReport& rep, const DemoReportInputs& in) {
  const auto& settings = in.scene.contains("settings") ? in.scene["settings"] : nlohmann::json();
  std::string generator = "?";
  if (in.scene.contains("generator"))
    generator = scalar(in.scene["generator"], "name") + " version " +
                scalar(in.scene["generator"], "version");
  rep.addInput("dataset", "synthetic ISS module (semloc synth), " + generator + ", seed " +
                              scalar(settings, "seed") + ", changes " +
                              scalar(settings, "changes") + ", " + scalar(settings, "width") + "x" +
                              scalar(settings, "height") + " raw, " +
                              scalar(settings, "map_frames") + " map frames, " +
                              std::to_string(in.runs.sequences.size()) + " query sequences of " +
                              scalar(settings, "frames") + " frames");
  rep.addInput("detections",
               "simulated detector (detections.json of each sequence: the generator's boxes with "
               "its detector-noise model: misses, false positives, jitter, class confusions)");
  rep.addInput("extractor", in.full_map.contains("extractor") ? in.full_map["extractor"].dump()
                                                              : in.options.features);
  rep.addInput("maps", "full: " + scalar(in.full_map, "landmarks") + " landmarks, " +
                           scalar(in.full_map, "file_bytes") +
                           " bytes; semantic (features only "
                           "inside static-class boxes): " +
                           scalar(in.semantic_map, "landmarks") + " landmarks, " +
                           scalar(in.semantic_map, "file_bytes") + " bytes");
  rep.addInput("localization",
               "modes " + nlohmann::json(in.runs.modes).dump() +
                   "; semantic on the semantic map, the others on the full map; success = within "
                   "0.3 m and 5 deg, frames not localized count as failures");
  rep.addInput("command",
               in.options.command_line.empty() ? "semloc demo" : in.options.command_line);
}

// Summary: the semantic modes against the baseline.
void addSummarySection(HtmlReport& rep, const DemoReportInputs& in) {
  rep.addSection("Summary");
  rep.addParagraph(
      "Each query sequence was recorded in the same module years after the map survey, after "
      "objects were moved, removed or added. A plain relocalizer matches features on everything; "
      "the semantic modes use the detector's boxes. The comparison with the baseline:");
  {
    std::istringstream lines(semanticVersusBaseline(in.runs));
    for (std::string line; std::getline(lines, line);) rep.addParagraph(line);
  }
}

// The relocalizer's settings that are not the paper's, in words.
std::string localizerSettingsText(const LocalizerOptions& o) {
  std::ostringstream s;
  s << "Relocalizer settings: " << o.candidates << " vocabulary-tree candidates, ratio test "
    << o.matcher.ratio << (o.per_class_ratio ? " within each class" : " pooled")
    << " in the semantic modes, RANSAC " << o.ransac.inlier_px << " px, success at "
    << o.min_inliers << " inliers. ";
  if (o.neighbourhood_m > 0)
    s << "Candidates are restricted to the neighbourhood of the best-scored map frame (camera "
         "centres within "
      << o.neighbourhood_m << " m, optical axes within " << o.neighbourhood_deg
      << " deg; not in the paper). ";
  else
    s << "Every candidate is matched (no neighbourhood restriction, as the paper and Astrobee). ";
  s << (o.movable_landmarks ? "exclude-movable matches every landmark. "
                            : "exclude-movable matches only landmarks of no movable class. ");
  const SemanticPriorOptions& p = o.prior;
  s << "semantic-weighted keeps every match and weighs it by its semantics (static same class "
    << p.static_weight << ", unlabelled " << p.unlabelled_weight << ", different static classes "
    << p.inconsistent_weight << ", movable " << p.movable_weight
    << ") in ordered sampling and in the RANSAC score; the words of keypoints in movable boxes "
       "weigh "
    << p.retrieval_movable_weight << " in retrieval; ";
  if (p.max_movable_share < 1)
    s << "a pose more than " << p.max_movable_share
      << " of whose inliers are movable is rejected. ";
  else
    s << "no pose is rejected for movable support. ";
  s << "semantic-fallback takes the semantic-weighted pose at " << o.fallback_inliers
    << " inliers or more, and otherwise the one with more inliers of it and the baseline's.";
  return s.str();
}

// Relocalization: success rates, error CDFs and the tables.
void addLocalizationSection(HtmlReport& rep, const DemoReportInputs& in) {
  rep.addSection("Relocalization against the map");
  rep.addParagraph(localizerSettingsText(demoLocalizerOptions(0, "baseline")));
  const std::vector<Table> tables = in.runs.tables();
  for (const auto& t : tables)
    if (t.title == "success rate")
      rep.addSvg(successRateFigure(t), "Success rate per sequence and mode");
  ModeErrors pos, rot;
  for (const auto& r : in.runs.runs)
    for (const auto& f : r.eval.frames) {
      if (f.estimated) {
        pos[r.mode].errors.push_back(f.position_m);
        rot[r.mode].errors.push_back(f.rotation_deg);
      } else {
        ++pos[r.mode].failures;
        ++rot[r.mode].failures;
      }
    }
  rep.addSvg(positionErrorCdf(pos, "Position error, all sequences"),
             "CDF of the position error per mode over every query frame (frames not localized "
             "never reach the curve: it ends below 1).");
  rep.addSvg(rotationErrorCdf(rot, "Rotation error, all sequences"),
             "CDF of the rotation error per mode over every query frame.");
  for (const auto& t : tables) rep.addTable(t);
  if (const auto& p = in.detections_pass) {
    rep.addSection("Relocalization with " + p->label + " detections", 3);
    rep.addParagraph(
        "Maps, localization and the relative-pose experiment again, with the boxes of " +
        p->source + ", beside the simulated detector's.");
    for (const auto& t : detectionsComparisonTables(tables, p->runs.tables(), p->label))
      rep.addTable(t);
  }
}

// Camera position and yaw over time of one sequence (the paper's tb_yaw figures).
void addTrajectorySection(HtmlReport& rep, const DemoReportInputs& in) {
  std::string traj_seq = in.trajectory_sequence;
  bool have = false;
  for (const auto& s : in.runs.sequences) have = have || s == traj_seq;
  if (!have && !in.runs.sequences.empty()) traj_seq = in.runs.sequences.front();
  if (!traj_seq.empty()) {
    rep.addSection("Camera position and yaw over time: " + traj_seq, 3);
    const Trajectory gt = readTrajectory(in.dataset_dir / traj_seq / "groundtruth.txt");
    for (const auto& mode : in.runs.modes) {
      const RunEvaluation* r = in.runs.find(traj_seq, mode);
      if (!r) continue;
      rep.addSvg(trajectoryFigure(gt, readTrajectory(r->trajectory), mode, traj_seq + ", " + mode),
                 "x, y, z (m) and yaw about the vertical axis (deg) against time: ground truth "
                 "(line) and the localized frames (markers), " +
                     mode + ".");
    }
  }
}

// The paper's image-matching experiment: error CDFs and tables.
void addRelposeSection(HtmlReport& rep, const DemoReportInputs& in) {
  rep.addSection("Relative pose: the paper's image-matching experiment");
  rep.addParagraph(
      "Each query frame is paired with its most similar map frame (vocabulary tree); the "
      "essential matrix is estimated without semantics (baseline), with features detected and "
      "matched within each class (pre), with class-consistent matches kept after matching "
      "(post) and, beyond the paper, with every match kept and weighed by its semantics in the "
      "RANSAC (weighted). Heading error: angle between the true and estimated translation "
      "directions.");
  ModeErrors head, rrot;
  for (const auto& p : in.relpose.pairs) {
    if (!p.eval.estimated) {
      ++rrot[p.mode].failures;
      if (!p.eval.rotation_only) ++head[p.mode].failures;
      continue;
    }
    rrot[p.mode].errors.push_back(p.eval.rotation_deg);
    if (!p.eval.rotation_only) head[p.mode].errors.push_back(p.eval.heading_deg);
  }
  rep.addSvg(headingErrorCdf(head, "Translation-heading error"),
             "CDF of the translation-heading error per mode (pairs with a baseline).");
  rep.addSvg(relativeRotationErrorCdf(rrot, "Relative rotation error"),
             "CDF of the relative rotation error per mode (every pair).");
  for (const auto& t : in.relpose.tables()) rep.addTable(t);
  if (in.relpose_learned) {
    rep.addSection("Learned features (XFeat) on the same pairs", 3);
    rep.addParagraph(kLearnedRowsNote);
    rep.addTable(learnedComparisonTable(in.relpose, *in.relpose_learned));
    for (const auto& t : in.relpose_learned->tables()) rep.addTable(t);
  } else if (!in.learned_note.empty()) {
    rep.addParagraph(in.learned_note);
  }
  if (const auto& p = in.detections_pass) {
    rep.addSection("Relative pose with " + p->label + " detections", 3);
    for (const auto& t :
         detectionsComparisonTables(in.relpose.tables(), p->relpose.tables(), p->label))
      rep.addTable(t);
  }
}

// Matches of the best and the worst frames.
void addMatchPictures(HtmlReport& rep, const DemoReportInputs& in) {
  if (!in.match_figures.empty()) {
    rep.addSection("Matches of the best and the worst frames");
    rep.addParagraph(
        "Query (left) and the map frame with the most inliers (right), boxes in class colours, "
        "inlier matches green and outliers red.");
    for (const auto& m : in.match_figures) rep.addImage(matchFigure(m), m.title, m.title);
  }
}

// Seconds per demo stage.
void addTimingSection(HtmlReport& rep, const DemoReportInputs& in) {
  rep.addSection("Time per stage");
  Table timing;
  timing.title = "demo stages";
  timing.row_header = "stage";
  timing.columns = {"seconds"};
  double total = 0;
  for (const auto& s : in.stages) {
    timing.addRow(s.name, {s.seconds}, 3);
    total += s.seconds;
  }
  timing.addRow("total", {total}, 3);
  rep.addTable(timing);
}

}  // namespace

void writeDemoReport(const DemoReportInputs& in, const fs::path& html_path) {
  HtmlReport rep("semloc demo: semantic relocalization on the synthetic ISS module");
  addReportInputs(rep, in);
  addSummarySection(rep, in);
  addLocalizationSection(rep, in);
  addTrajectorySection(rep, in);
  addRelposeSection(rep, in);
  addMatchPictures(rep, in);
  addTimingSection(rep, in);
  rep.write(html_path);
}

}  // namespace semloc
