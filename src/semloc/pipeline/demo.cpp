#include "semloc/pipeline/demo.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <thread>

#include "semloc/features/model_path.h"
#include "semloc/features/xfeat/xfeat_model.h"
#include "semloc/io/completion.h"
#include "semloc/io/dataset.h"
#include "semloc/localization/sequence_localizer.h"
#include "semloc/map/map_file.h"
#include "semloc/map/map_ops.h"
#include "semloc/map/sparse_map.h"
#include "semloc/pipeline/demo_detections.h"
#include "semloc/pipeline/demo_report.h"
#include "semloc/pipeline/learned_rows.h"
#include "semloc/pipeline/relpose_experiment.h"
#include "semloc/pipeline/run_tables.h"
#include "semloc/synth/generator.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/resource_paths.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string>& quickSequences() {
  static const std::vector<std::string> s = {"td_yaw", "iva_kibo_trans", "iva_kibo_rot"};
  return s;
}

nlohmann::json readJsonIfPresent(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

}  // namespace

void DemoOptions::Check() const {
  require(!out.empty(), "demo: the output folder must not be empty");
  require(threads >= 0, "demo: threads must be >= 0");
  require(!modes.empty(), "demo: no localization mode");
  for (const auto& m : modes) localizationModeFromName(m);  // throws OptionError
  ExtractorOptions e;
  e.name = features;
  e.dynamic_min = dynamic_min;
  e.dynamic_max = dynamic_max;
  e.Check();
  const DemoDetections d = demoDetectionsFromName(detections);  // throws OptionError
  require(detector.empty() || d == DemoDetections::kLearned,
          "demo: --detector goes with --detections learned");
  synthOptions().Check();
  mapOptions().Check();
}

SynthOptions DemoOptions::synthOptions() const {
  SynthOptions s;
  s.seed = seed;
  s.changes = changes;
  s.threads = threads;
  s.texture_dir = textures;
  if (quick) {
    s.sequences = quickSequences();
    s.frames = 15;
    s.map_frames = 60;
    s.stats_frames = 2;
  }
  return s;
}

MapBuildOptions DemoOptions::mapOptions() const {
  MapBuildOptions m;
  m.extractor.name = features;
  m.extractor.dynamic_min = dynamic_min;
  m.extractor.dynamic_max = dynamic_max;
  m.extractor.model = model;
  if (m.extractor.learned()) {
    m.matcher.ratio = MatcherOptions::mutualNearest().ratio;
    m.matcher.mutual = true;
  }
  m.seed = seed;
  m.matcher.seed = seed;
  m.vocabulary.seed = seed;
  m.keep = "all";
  m.threads = threads;
  return m;
}

nlohmann::json DemoOptions::toJson() const {
  return {{"out", out.string()},
          {"quick", quick},
          {"seed", seed},
          {"changes", changeLevelName(changes)},
          {"features", features},
          {"dynamic_min", dynamic_min},
          {"dynamic_max", dynamic_max},
          {"modes", modes},
          {"learned", learned},
          {"threads", threads},
          {"synth", synthOptions().toJson()},
          {"map", mapOptions().toJson()}};
}

namespace {

// The options as JSON, with the detections when they are not the default simulated ones (the
// default run's files stay as they were).
nlohmann::json optionsJson(const DemoOptions& o) {
  nlohmann::json j = o.toJson();
  if (o.detections != DemoOptions().detections) {
    j["detections"] = o.detections;
    j["detector"] = o.detector;
  }
  return j;
}

}  // namespace

nlohmann::json DemoResult::toJson() const {
  nlohmann::json st = nlohmann::json::array();
  for (const auto& s : stages) st.push_back({{"stage", s.name}, {"seconds", s.seconds}});
  return {{"out", out.string()},    {"report", report.string()},
          {"sequences", sequences}, {"modes", modes},
          {"stages", st},           {"total_seconds", total_seconds}};
}

namespace {

// Stage 1: the synthetic dataset.
void makeDataset(const DemoOptions& o, const fs::path& dir, const DemoProgress& progress) {
  const SynthOptions so = o.synthOptions();
  if (o.reuse && isComplete(dir)) {  // a dataset without its marker is rewritten
    auto scene = readJsonIfPresent(dir / "scene.json");
    nlohmann::json want = so.toJson();
    want.erase("threads");  // the output does not depend on it
    if (scene.is_object() && scene.contains("settings")) {
      scene["settings"].erase("threads");
      if (scene["settings"] == want) return;
    }
  }
  std::function<void(size_t, size_t)> p;
  if (progress) p = [&progress](size_t d, size_t t) { progress("synth", d, t); };
  generateSynthDataset(so, dir, p);
}

// Stage 2: the full map (every keypoint; baseline, semantic-fallback, exclude-movable) and the
// semantic map (the paper's: features detected only inside static-class boxes, static
// landmarks only; serves `semantic`).
// `pass` names a second detections pass ("" = the simulated one): its boxes and stage names.
void makeMaps(const DemoOptions& o, const fs::path& dataset, const fs::path& maps,
              const DemoProgress& progress, std::vector<DemoStage>& stages,
              const std::string& pass = "") {
  SequenceSource src;
  src.dir = dataset / kMapSequenceName;
  if (!pass.empty()) src.detections = src.dir / demoDetectionsFile(demoDetectionsFromName(pass));
  const std::string suffix = pass.empty() ? "" : " (" + pass + ")";
  std::optional<MapSequence> seq;
  for (const std::string keep : {"all", "static"}) {
    const std::string name = (keep == "all" ? "full" : "semantic");
    const fs::path map_path = maps / (name + ".map"), log = maps / (name + ".map.log.json");
    MapBuildOptions mo = o.mapOptions();
    mo.keep = keep;
    if (o.reuse && pass.empty() && fs::exists(map_path)) {  // a second pass is always rebuilt
      const auto j = readJsonIfPresent(log);
      if (j.is_object() && j.contains("options") && j["options"] == mo.toJson()) continue;
    }
    const Stopwatch timer;
    if (!seq) seq = loadMapSequence(src);
    BuildProgress bp;
    if (progress)
      bp = [&progress, name, suffix](const std::string& stage, size_t d, size_t t) {
        progress("map " + name + suffix + ": " + stage, d, t);
      };
    const MapBuildResult r = buildMap(*seq, mo, nullptr, bp);
    saveMap(map_path, r.map);
    writeFileAtomic(
        log,
        nlohmann::json({{"options", mo.toJson()}, {"stats", r.stats.toJson()}}).dump(2) + "\n");
    stages.push_back({"map " + name + suffix, timer.seconds()});
  }
}

}  // namespace

namespace {

// Stage 3: every query sequence in every mode. `semantic` runs on the semantic map (the paper's),
// the others need the unlabelled keypoints of the full map.
std::vector<DemoRun> localizeAll(const DemoOptions& o, const SparseMap& full,
                                 const SparseMap& semantic,
                                 const std::vector<SequenceData>& sequences, const fs::path& runs,
                                 const DemoProgress& progress,
                                 const std::string& detections =
                                     "detections.json (simulated "
                                     "detector)") {
  size_t total_frames = 0;
  for (const SequenceData& seq : sequences) total_frames += seq.frames.size() * o.modes.size();
  std::vector<DemoRun> records;
  size_t done = 0;
  for (const auto& mode_name : o.modes) {
    LocalizerOptions lo = demoLocalizerOptions(o.seed, mode_name, full.extractor.learned());
    lo.model = o.model;
    const bool on_semantic = lo.mode == LocalizationMode::kSemantic;
    const Localizer localizer(on_semantic ? semantic : full, lo);
    for (size_t si = 0; si < sequences.size(); ++si) {
      const SequenceData& seq = sequences[si];
      const size_t base = done;
      LocalizeProgress lp;
      if (progress)
        lp = [&progress, base, total_frames](size_t d, size_t) {
          progress("localize", base + d, total_frames);
        };
      SequenceLocalization s = localizeSequence(
          localizer, seq, seq.detections ? &*seq.detections : nullptr, o.threads, lp);
      done += seq.frames.size();
      nlohmann::json settings = lo.toJson();
      settings["map"] = on_semantic ? "maps/semantic.map" : "maps/full.map";
      settings["sequence"] = "dataset/" + seq.name;
      settings["detections"] = detections;
      writeLocalization(runs / seq.name / mode_name, s, settings);
      records.push_back({mode_name, si, std::move(s)});
    }
  }
  return records;
}

// Stage 4: the relative-pose experiment (the paper's image matching) on the full map.
RelposeExperiment relposeOnFullMap(const DemoOptions& o, const SparseMap& full,
                                   const fs::path& dataset,
                                   const std::vector<std::string>& sequences,
                                   const DemoProgress& progress, const std::string& pass = "") {
  RelposeExperimentOptions ro;
  ro.sequences = sequences;
  ro.threads = o.threads;
  ro.two_view.matcher.seed = o.seed;
  if (!pass.empty()) ro.detections_file = demoDetectionsFile(demoDetectionsFromName(pass));
  const std::string label = pass.empty() ? "relpose" : "relpose (" + pass + ")";
  RelposeProgress rp;
  if (progress) rp = [&progress, label](size_t d, size_t t) { progress(label, d, t); };
  const RelposeExperiment relpose = runRelposeExperiment(full, dataset, ro, rp);
  writeRelposeTables(relpose, (pass.empty() ? o.out : o.out / pass) / "results");
  return relpose;
}

// Stage 4b: the learned rows, XFeat (top-4096, mutual nearest neighbours) on the same pairs
// (retrieval by the full map), written to results/learned/. Empty, with a note, without the model.
std::optional<RelposeExperiment> relposeLearned(const DemoOptions& o, const SparseMap& full,
                                                const fs::path& dataset,
                                                const std::vector<std::string>& sequences,
                                                const DemoProgress& progress, std::string& note) {
  if (!o.learned || full.extractor.learned()) return std::nullopt;
  if (!modelAvailable(xfeat::kModelFileName, o.model)) {
    note = "XFeat model " + std::string(xfeat::kModelFileName) +
           " not found (--model, $SEMLOC_MODELS, share/semloc/models beside the executable): "
           "the learned rows "
           "of the relative-pose experiment are left out.";
    return std::nullopt;
  }
  RelposeExperimentOptions ro;
  ro.sequences = sequences;
  ro.threads = o.threads;
  ro.two_view.matcher = MatcherOptions::mutualNearest();
  ro.two_view.matcher.seed = o.seed;
  ro.pair_extractor = ExtractorOptions::xfeat(0, o.model);
  // The paper's three modes: XFeat's rows are most of the demo's time (issue 15).
  ro.modes = {TwoViewMode::kBaseline, TwoViewMode::kPre, TwoViewMode::kPost};
  RelposeProgress rp;
  if (progress) rp = [&progress](size_t d, size_t t) { progress("relpose xfeat", d, t); };
  RelposeExperiment relpose = runRelposeExperiment(full, dataset, ro, rp);
  writeRelposeTables(relpose, o.out / "results" / "learned");
  return relpose;
}

// The learned rows as printed: the note, the comparison table and XFeat's own tables.
std::string learnedMarkdown(const RelposeExperiment& classical,
                            const std::optional<RelposeExperiment>& learned) {
  if (!learned) return "";
  return "## Relative pose, learned features (XFeat)\n\n" + std::string(kLearnedRowsNote) + "\n\n" +
         learnedComparisonTable(classical, *learned).toMarkdown() + "\n" + learned->toMarkdown() +
         "\n";
}

// What the report shows besides the tables: settings, the scene, both maps' summaries and the
// match pictures.
DemoReportInputs reportInputs(const DemoOptions& o, const fs::path& dataset, const fs::path& maps,
                              const SparseMap& full, const SparseMap& semantic,
                              const std::vector<SequenceData>& sequences,
                              const std::vector<DemoRun>& records) {
  DemoReportInputs ri;
  ri.options = o;
  ri.scene = readJsonIfPresent(dataset / "scene.json");
  ri.full_map = mapInfo(full);
  ri.full_map["file_bytes"] = fs::file_size(maps / "full.map");
  ri.semantic_map = mapInfo(semantic);
  ri.semantic_map["file_bytes"] = fs::file_size(maps / "semantic.map");
  ri.dataset_dir = dataset;
  ri.match_figures = demoMatchFigures(o.modes, o.seed, full, semantic, dataset / kMapSequenceName,
                                      sequences, records);
  return ri;
}

// Stage 1b of --detections learned: the detector on every sequence's gray/ images.
std::string detectDataset(const DemoOptions& o, const fs::path& dataset,
                          const std::vector<std::string>& names, const DemoProgress& progress) {
  const fs::path model = findModel(kIssDetectorModelName, o.detector, "--detector");
  std::vector<fs::path> dirs = {dataset / kMapSequenceName};
  for (const auto& n : names) dirs.push_back(dataset / n);
  const int threads = o.threads > 0
                          ? o.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::function<void(size_t, size_t)> p;
  if (progress) p = [&progress](size_t d, size_t t) { progress("detect", d, t); };
  const DemoDetectorRun r = detectSequences(model, dirs, threads, p);
  std::ostringstream s;
  s << "detector " << model.filename().string() << " on " << r.images << " images (median "
    << std::fixed << std::setprecision(1) << r.median_ms << " ms per image)";
  return s.str();
}

// The second pass of --detections learned|gt: both maps, every sequence in every mode and the
// relative-pose experiment with those boxes, under OUT/<pass>/ (maps/, runs/, results/).
std::optional<DemoDetectionsPass> runDetectionsPass(const DemoOptions& o, const fs::path& dataset,
                                                    const std::vector<std::string>& names,
                                                    const DemoProgress& progress,
                                                    std::vector<DemoStage>& stages) {
  const DemoDetections kind = demoDetectionsFromName(o.detections);
  if (kind == DemoDetections::kSimulated) return std::nullopt;
  const std::string pass = demoDetectionsName(kind), file = demoDetectionsFile(kind);
  const fs::path base = o.out / pass;
  DemoDetectionsPass p;
  p.label = demoDetectionsLabel(kind);
  p.source = file + " (ground-truth boxes)";
  Stopwatch stage;
  if (kind == DemoDetections::kLearned) {
    p.source = file + ": " + detectDataset(o, dataset, names, progress);
    stages.push_back({"detect", stage.lapSeconds()});
  }
  makeMaps(o, dataset, base / "maps", progress, stages, pass);
  stage.restart();
  const SparseMap full = loadMap(base / "maps" / "full.map");
  const SparseMap semantic = loadMap(base / "maps" / "semantic.map");
  std::vector<SequenceData> sequences;
  for (const auto& name : names)
    sequences.push_back(readSequence(dataset / name, {.detections_file = file}));
  localizeAll(o, full, semantic, sequences, base / "runs", progress, p.source);
  stages.push_back({"localize (" + pass + ")", stage.lapSeconds()});
  p.relpose = relposeOnFullMap(o, full, dataset, names, progress, pass);
  stages.push_back({"relpose (" + pass + ")", stage.lapSeconds()});
  p.runs = evaluateRuns(base / "runs", dataset);
  writeLocalizationTables(p.runs, base / "results");
  return p;
}

// The second pass's tables as printed: its comparison with the simulated pass, then its own.
std::string passMarkdown(const LocalizationRuns& runs, const RelposeExperiment& relpose,
                         const std::optional<DemoDetectionsPass>& p) {
  if (!p) return "";
  std::string md = "\n## Relocalization, " + p->label + " detections\n\n" + p->source + "\n\n";
  for (const Table& t : detectionsComparisonTables(runs.tables(), p->runs.tables(), p->label))
    md += t.toMarkdown() + "\n";
  md += p->runs.toMarkdown() + "\n## Relative pose, " + p->label + " detections\n\n";
  for (const Table& t : detectionsComparisonTables(relpose.tables(), p->relpose.tables(), p->label))
    md += t.toMarkdown() + "\n";
  return md + p->relpose.toMarkdown();
}

}  // namespace

DemoResult runDemo(const DemoOptions& o, const DemoProgress& progress) {
  o.Check();
  const Stopwatch total;
  DemoResult res;
  res.out = o.out;
  res.modes = o.modes;
  const fs::path dataset = o.out / "dataset", maps = o.out / "maps", runs = o.out / "runs";
  fs::create_directories(maps);
  clearCompletion(o.out);  // written last: a folder without it is a run that did not finish

  Stopwatch stage;
  makeDataset(o, dataset, progress);
  res.stages.push_back({"synth", stage.lapSeconds()});
  res.sequences = o.synthOptions().sequences;
  makeMaps(o, dataset, maps, progress, res.stages);

  stage.restart();
  const SparseMap full = loadMap(maps / "full.map");
  const SparseMap semantic = loadMap(maps / "semantic.map");
  std::vector<SequenceData> sequences;
  for (const auto& name : res.sequences) sequences.push_back(readSequence(dataset / name));
  const std::vector<DemoRun> records = localizeAll(o, full, semantic, sequences, runs, progress);
  res.stages.push_back({"localize", stage.lapSeconds()});

  const RelposeExperiment relpose = relposeOnFullMap(o, full, dataset, res.sequences, progress);
  res.stages.push_back({"relpose", stage.lapSeconds()});
  std::string learned_note;
  const std::optional<RelposeExperiment> learned =
      relposeLearned(o, full, dataset, res.sequences, progress, learned_note);
  if (learned) res.stages.push_back({"relpose xfeat", stage.lapSeconds()});
  if (!learned_note.empty()) res.notes.push_back(learned_note);

  // Stage 5: evaluation tables.
  const LocalizationRuns evaluated = evaluateRuns(runs, dataset);
  writeLocalizationTables(evaluated, o.out / "results");
  res.tables_markdown = "## Relocalization\n\n" + evaluated.toMarkdown() +
                        "\n## Relative pose\n\n" + relpose.toMarkdown() + "\n" +
                        learnedMarkdown(relpose, learned) + semanticVersusBaseline(evaluated);
  res.stages.push_back({"evaluate", stage.lapSeconds()});

  // Stage 5b (--detections learned|gt): the second pass, beside the simulated one.
  const std::optional<DemoDetectionsPass> pass =
      runDetectionsPass(o, dataset, res.sequences, progress, res.stages);
  res.tables_markdown += passMarkdown(evaluated, relpose, pass);
  stage.restart();

  // Stage 6: the report.
  if (progress) progress("report", 0, 1);
  DemoReportInputs ri = reportInputs(o, dataset, maps, full, semantic, sequences, records);
  ri.runs = evaluated;
  ri.relpose = relpose;
  ri.relpose_learned = learned;
  ri.learned_note = learned_note;
  ri.detections_pass = pass;
  res.report = o.out / "report" / "index.html";
  fs::create_directories(res.report.parent_path());
  res.stages.push_back({"report", stage.lapSeconds()});
  ri.stages = res.stages;
  writeDemoReport(ri, res.report);
  if (progress) progress("report", 1, 1);

  res.total_seconds = total.seconds();
  nlohmann::json j = res.toJson();
  j["options"] = optionsJson(o);
  j["command_line"] = o.command_line;
  writeFileAtomic(o.out / "demo.json", j.dump(2) + "\n");
  markComplete(o.out, {{"written_by", "semloc demo"}, {"options", optionsJson(o)}});
  return res;
}

}  // namespace semloc
