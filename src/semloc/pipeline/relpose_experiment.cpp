#include "semloc/pipeline/relpose_experiment.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "semloc/evaluation/error_stats.h"
#include "semloc/io/dataset.h"
#include "semloc/io/image.h"
#include "semloc/pipeline/relpose_stats.h"
#include "semloc/pipeline/run_tables.h"
#include "semloc/synth/synth_options.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/stopwatch.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Evenly spaced indices into n frames (first and last kept); all when max_frames is 0 or >= n.
std::vector<size_t> pickFrames(size_t n, int max_frames) {
  std::vector<size_t> out;
  if (max_frames <= 0 || static_cast<size_t>(max_frames) >= n) {
    for (size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  if (max_frames == 1) return {0};
  for (int i = 0; i < max_frames; ++i)
    out.push_back(static_cast<size_t>(
        std::llround(static_cast<double>(i) * static_cast<double>(n - 1) / (max_frames - 1))));
  return out;
}

RelposeModeStats computeStats(const std::string& sequence, const std::string& mode,
                              const std::vector<const RelposeExperimentPair*>& pairs) {
  RelposeModeStats s;
  s.sequence = sequence;
  s.mode = mode;
  std::vector<const TwoViewEvaluation*> all, translation, rotation_only;
  std::vector<double> matches, inliers;
  for (const auto* p : pairs) {
    all.push_back(&p->eval);
    (p->eval.rotation_only ? rotation_only : translation).push_back(&p->eval);
    matches.push_back(p->matches);
    inliers.push_back(p->inliers);
  }
  const RelposeGroupStats a = relposeGroupStats(all);
  const RelposeGroupStats t = relposeGroupStats(translation);
  const RelposeGroupStats r = relposeGroupStats(rotation_only);
  // Errors of a group without an estimated pair are missing (NaN), not 0.
  auto orNaN = [](const RelposeGroupStats& g, double v) { return g.estimated ? v : kNaN; };
  s.pairs = a.pairs;
  s.estimated = a.estimated;
  s.accurate = a.accurate;
  s.estimated_rate = s.pairs ? static_cast<double>(s.estimated) / s.pairs : 0.0;
  s.accurate_rate = s.pairs ? static_cast<double>(s.accurate) / s.pairs : 0.0;
  s.translation_pairs = t.pairs;
  s.translation_estimated = t.estimated;
  s.mean_heading_deg = orNaN(t, t.mean_heading_deg);
  s.mean_rotation_deg = orNaN(t, t.mean_rotation_deg);
  s.median_heading_deg = orNaN(t, t.median_heading_deg);
  s.median_rotation_deg = orNaN(t, t.median_rotation_deg);
  s.median_all_heading_deg = t.pairs ? t.median_all_heading_deg : kNaN;
  s.median_all_rotation_deg = t.pairs ? t.median_all_rotation_deg : kNaN;
  s.mean_correct_ratio = a.mean_correct_ratio;
  s.mean_matches = matches.empty() ? 0.0 : ErrorStats::of(matches).mean;
  s.mean_inliers = inliers.empty() ? 0.0 : ErrorStats::of(inliers).mean;
  s.rotation_only_pairs = r.pairs;
  s.rotation_only_estimated = r.estimated;
  s.rotation_only_mean_rotation_deg = orNaN(r, r.mean_rotation_deg);
  return s;
}

std::vector<Detection> detectionsOf(const SequenceData& seq, const std::string& key,
                                    cv::Size size) {
  if (!seq.detections) return {};
  return clipDetections(seq.detections->find(key), size, key);
}

}  // namespace

void RelposeExperimentOptions::Check() const {
  require(!modes.empty(), "relpose experiment: no modes");
  require(max_frames >= 0, "relpose experiment: max_frames must be >= 0 (0 = every frame)");
  require(threads >= 0, "relpose experiment: threads must be >= 0 (0 = all cores)");
  require(!detections_file.empty(), "relpose experiment: no detections file name");
  TwoViewOptions o = two_view;
  o.extractor = {};
  o.Check();
  if (pair_extractor) pair_extractor->Check();
  if (hloc) {
    require(!pair_extractor, "relpose experiment: hloc's matches replace the pair extractor");
    for (auto m : modes)
      require(m != TwoViewMode::kPre,
              "relpose experiment: mode 'pre' extracts semloc's own features inside the boxes; "
              "hloc's matches run in baseline and post");
  }
}

nlohmann::json RelposeModeStats::toJson() const {
  return {{"sequence", sequence},
          {"mode", mode},
          {"pairs", pairs},
          {"estimated", estimated},
          {"accurate", accurate},
          {"estimated_rate", estimated_rate},
          {"accurate_rate", accurate_rate},
          {"translation_pairs", translation_pairs},
          {"translation_estimated", translation_estimated},
          {"mean_heading_deg", numberOrNull(mean_heading_deg)},
          {"mean_rotation_deg", numberOrNull(mean_rotation_deg)},
          {"median_heading_deg", numberOrNull(median_heading_deg)},
          {"median_rotation_deg", numberOrNull(median_rotation_deg)},
          {"median_all_heading_deg", numberOrNull(median_all_heading_deg)},
          {"median_all_rotation_deg", numberOrNull(median_all_rotation_deg)},
          {"mean_correct_ratio", mean_correct_ratio},
          {"mean_matches", mean_matches},
          {"mean_inliers", mean_inliers},
          {"rotation_only_pairs", rotation_only_pairs},
          {"rotation_only_estimated", rotation_only_estimated},
          {"rotation_only_mean_rotation_deg", numberOrNull(rotation_only_mean_rotation_deg)}};
}

const RelposeModeStats* RelposeExperiment::find(const std::string& sequence,
                                                const std::string& mode) const {
  for (const auto& s : stats)
    if (s.sequence == sequence && s.mode == mode) return &s;
  return nullptr;
}

namespace {

// One query frame of the experiment: its sequence and frame index.
struct QueryJob {
  size_t seq = 0, frame = 0;
};

// What the experiment reads before it runs: the map survey (images, detections and true poses
// of the map frames), each map frame's survey frame, the query sequences and the query frames.
struct ExperimentData {
  SequenceData survey;
  std::vector<size_t> survey_of_frame;  // per map frame
  std::vector<std::string> names;       // query sequences, in table order
  std::vector<SequenceData> seqs;
  std::vector<QueryJob> jobs;
};

void requireDetections(const SequenceData& s, bool semantic, const std::string& file) {
  if (semantic && !s.detections)
    throw InputError((s.dir / file).string() + ": not found (modes pre/post need detections)");
}

// The survey frame of each map frame (by key), which must have a true pose.
std::vector<size_t> surveyFramesOfMap(const SparseMap& map, const SequenceData& survey) {
  std::map<std::string, size_t> survey_index;
  for (size_t i = 0; i < survey.frames.size(); ++i) survey_index[survey.frames[i].key] = i;
  std::vector<size_t> out(map.frames.size());
  for (size_t f = 0; f < map.frames.size(); ++f) {
    const auto it = survey_index.find(map.frames[f].name);
    if (it == survey_index.end())
      throw InputError((survey.dir / "gray.txt").string() + ": map frame '" + map.frames[f].name +
                       "' is not in the survey");
    if (!survey.frames[it->second].T_world_cam)
      throw InputError((survey.dir / "groundtruth.txt").string() + ": no pose for map frame '" +
                       map.frames[f].name + "'");
    out[f] = it->second;
  }
  return out;
}

// The query sequences (options.sequences, or every sequence but the survey in table order).
std::vector<std::string> querySequenceNames(const fs::path& dataset_dir,
                                            const RelposeExperimentOptions& options) {
  std::vector<std::string> names = options.sequences;
  if (names.empty()) {
    for (const auto& d : listSequences(dataset_dir))
      if (d.filename() != kMapSequenceName) names.push_back(d.filename().string());
    names = orderNames(names, synthSequenceNames());
  }
  if (names.empty()) throw InputError(dataset_dir.string() + ": no query sequences");
  return names;
}

SequenceData readQuerySequence(const fs::path& dir, bool semantic, const std::string& detections) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": sequence folder not found");
  SequenceData s = readSequence(dir, {.detections_file = detections, .require_groundtruth = true});
  if (!s.camera) throw InputError(s.dir.string() + ": no calibration for gray/");
  requireDetections(s, semantic, detections);
  for (const auto& f : s.frames)
    if (!f.T_world_cam)
      throw InputError((s.dir / "groundtruth.txt").string() + ": no pose for timestamp " +
                       std::to_string(f.timestamp_ns));
  return s;
}

ExperimentData readExperimentData(const SparseMap& map, const fs::path& dataset_dir,
                                  const RelposeExperimentOptions& options, bool semantic) {
  ExperimentData d;
  const std::string& file = options.detections_file;
  d.survey = readSequence(dataset_dir / kMapSequenceName,
                          {.detections_file = file, .require_groundtruth = true});
  requireDetections(d.survey, semantic, file);
  d.survey_of_frame = surveyFramesOfMap(map, d.survey);
  d.names = querySequenceNames(dataset_dir, options);
  for (const auto& n : d.names)
    d.seqs.push_back(readQuerySequence(dataset_dir / n, semantic, file));
  for (size_t s = 0; s < d.seqs.size(); ++s)
    for (size_t f : pickFrames(d.seqs[s].frames.size(), options.max_frames))
      d.jobs.push_back({s, f});
  return d;
}

// The retrieved map frame's image, camera and detections, with its map features as its
// whole-image features when the map keeps them all (baseline and post reuse them).
TwoViewImage mapFrameImage(const SparseMap& map, const ExperimentData& d, int f,
                           Features& features) {
  const SequenceFrame& sf = d.survey.frames[d.survey_of_frame.at(static_cast<size_t>(f))];
  TwoViewImage ref;
  ref.gray = loadGray(sf.image);
  if (ref.gray.cols != map.camera.width || ref.gray.rows != map.camera.height)
    throw InputError(sf.image.string() + ": image size differs from the map's camera");
  ref.camera = map.camera;
  ref.detections = detectionsOf(d.survey, sf.key, ref.gray.size());
  if (map.keep == "all") {
    features.keypoints = map.frames[f].keypoints;
    features.descriptors = map.frames[f].descriptors;
    features.norm = map.descriptor_norm;
    ref.unmasked = &features;
  }
  return ref;
}

// One pair in one mode: the two-view pipeline and its evaluation against the true pose. `cache`:
// the pair's, shared by its modes.
void runPairMode(const ExtractorOptions& extractor, const SparseMap& map, const TwoViewImage& query,
                 const TwoViewImage& ref, const Rigid3& T_ref_query, TwoViewOptions o,
                 const ExternalMatches* external, TwoViewPairCache& cache,
                 RelposeExperimentPair& p) {
  o.extractor = extractor;
  const TwoViewResult r = external ? runTwoViewExternal(query, ref, *external, map.classes, o)
                                   : runTwoView(query, ref, map.classes, o, &cache);
  p.keypoints_query = static_cast<int>(r.features0.size());
  p.keypoints_map = static_cast<int>(r.features1.size());
  p.matches = static_cast<int>(r.matches.size());
  p.inliers = r.pose.num_inliers;
  p.pose_rotation_only = r.pose.success && r.pose.rotation_only;
  p.eval = evaluateTwoView(r, ref.camera, T_ref_query, o);
  p.ms_features = r.ms_features;
  p.ms_matching = r.ms_matching;
  p.ms_pose = r.ms_pose;
}

// The whole-image features of one image of a pair with the pair extractor `ex`, set as
// img.unmasked; and, when a mode is pre and its features come from the same network pass
// (preSharesNetworkPass), pre's too (img.masked), from one call of the extractor.
void pairFeatures(const FeatureExtractor& ex, const ClassSet& classes,
                  const RelposeExperimentOptions& options, TwoViewImage& img, Features& whole,
                  Features& pre) {
  const bool share = preSharesNetworkPass(ex.options()) &&
                     std::find(options.modes.begin(), options.modes.end(), TwoViewMode::kPre) !=
                         options.modes.end();
  std::vector<cv::Mat> masks = {cv::Mat()};
  if (share) masks.push_back(preUnionMask(img, classes, options.two_view));
  std::vector<Features> f = ex.extractEach(img.gray, masks);
  whole = std::move(f[0]);
  img.unmasked = &whole;
  if (!share) return;
  pre = std::move(f[1]);
  img.masked = &pre;
}

// One query frame: retrieval of its best map frame (timed), then every mode on that pair.
// `pairs` are the query's records, one per mode. Returns the retrieval milliseconds.
double runQuery(const SparseMap& map, const ExperimentData& d, const QueryJob& job,
                const RelposeExperimentOptions& options, const HlocPairSource* hloc,
                const std::vector<std::string>& modes, RelposeExperimentPair* pairs) {
  const SequenceData& seq = d.seqs[job.seq];
  const SequenceFrame& qf = seq.frames[job.frame];
  const Stopwatch retrieval;
  TwoViewImage query;
  query.gray = loadGray(qf.image);
  query.camera = *seq.camera;
  query.detections = detectionsOf(seq, qf.key, query.gray.size());
  const Features qfeat = createExtractor(map.extractor)->extract(query.gray, cv::Mat());
  const auto hits = qfeat.descriptors.empty() ? std::vector<RetrievalResult>{}
                                              : map.queryFrames(qfeat.descriptors, 1);
  const double ms = retrieval.ms();
  for (size_t m = 0; m < modes.size(); ++m) {
    pairs[m].sequence = seq.name;
    pairs[m].mode = modes[m];
    pairs[m].query = qf.key;
  }
  if (hits.empty()) return ms;
  const int f = hits.front().frame;
  Features ref_features;
  TwoViewImage ref = mapFrameImage(map, d, f, ref_features);
  query.unmasked = &qfeat;  // extracted for retrieval: baseline and post reuse it
  const ExtractorOptions& extractor =
      options.pair_extractor ? *options.pair_extractor : map.extractor;
  // Another extractor: its whole-image features (and pre's, where they share the network
  // pass), once per pair.
  Features pair_query, pair_ref, pre_query, pre_ref;
  if (options.pair_extractor) {
    const auto ex = createExtractor(extractor);
    pairFeatures(*ex, map.classes, options, query, pair_query, pre_query);
    pairFeatures(*ex, map.classes, options, ref, pair_ref, pre_ref);
  }
  const SequenceFrame& sf = d.survey.frames[d.survey_of_frame.at(static_cast<size_t>(f))];
  const Rigid3 T_ref_query = relativePose(*qf.T_world_cam, *sf.T_world_cam);
  std::optional<ExternalMatches> external;
  if (hloc)
    external = hloc->pair(seq.name + "/" + qf.key, std::string(kMapSequenceName) + "/" + sf.key,
                          query.gray.size(), ref.gray.size());
  TwoViewPairCache cache;
  for (size_t m = 0; m < modes.size(); ++m) {
    RelposeExperimentPair& p = pairs[m];
    p.map_frame = map.frames[f].name;
    p.map_frame_index = f;
    p.retrieval_score = hits.front().score;
    p.baseline_m = T_ref_query.translation().norm();
    TwoViewOptions o = options.two_view;
    o.mode = options.modes[m];
    runPairMode(extractor, map, query, ref, T_ref_query, o, external ? &*external : nullptr, cache,
                p);
  }
  return ms;
}

// Statistics per sequence and mode, then pooled over the sequences ("all").
void addStats(RelposeExperiment& ex) {
  auto select = [&](const std::string* sequence, const std::string& mode) {
    std::vector<const RelposeExperimentPair*> sel;
    for (const auto& p : ex.pairs)
      if ((!sequence || p.sequence == *sequence) && p.mode == mode) sel.push_back(&p);
    return sel;
  };
  for (const auto& name : ex.sequences)
    for (const auto& mode : ex.modes)
      ex.stats.push_back(computeStats(name, mode, select(&name, mode)));
  for (const auto& mode : ex.modes)
    ex.stats.push_back(computeStats("all", mode, select(nullptr, mode)));
}

nlohmann::json experimentSettings(const SparseMap& map, const RelposeExperimentOptions& options,
                                  size_t query_frames) {
  nlohmann::json j = {{"extractor", map.extractor.toJson()},
                      {"static_only", options.two_view.static_only},
                      {"pre_passes", prePassesName(options.two_view.pre_passes)},
                      {"pre_pass_budget", options.two_view.pre_pass_budget},
                      {"matcher_ratio", options.two_view.matcher.ratio},
                      {"epipolar_threshold", options.two_view.correct.epipolar_threshold},
                      {"five_point_ransac", fivePointRansacName(options.two_view.pose.ransac)},
                      {"rotation_only_baseline_m", options.two_view.correct.rotation_only_baseline},
                      {"accurate_rotation_deg", options.two_view.accurate_rotation_deg},
                      {"accurate_heading_deg", options.two_view.accurate_heading_deg},
                      {"max_frames", options.max_frames},
                      {"query_frames", query_frames},
                      {"map_frames", map.frames.size()}};
  if (options.hloc)
    j["matches"] = {{"source", "hloc"},
                    {"features", options.hloc->features.string()},
                    {"matches", options.hloc->matches.string()}};
  if (options.pair_extractor) {
    j["pair_extractor"] = options.pair_extractor->toJson();
    j["matcher_mutual"] = options.two_view.matcher.mutual;
  }
  return j;
}

// Runs one(j) for j in [0, n) on `threads` workers (TBB; 0 = all cores, 1 = this thread).
void forEachJob(size_t n, int threads, const std::function<void(size_t)>& one) {
  if (threads == 1) {
    for (size_t j = 0; j < n; ++j) one(j);
    return;
  }
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : threads);
  arena.execute([&] { tbb::parallel_for(size_t{0}, n, [&](size_t j) { one(j); }); });
}

}  // namespace

RelposeExperiment runRelposeExperiment(const SparseMap& map, const fs::path& dataset_dir,
                                       const RelposeExperimentOptions& options,
                                       const RelposeProgress& progress) {
  options.Check();
  const Stopwatch wall;
  if (map.frames.empty() || map.vocabulary.empty())
    throw InputError("relpose experiment: the map has no frames or no vocabulary");
  if (!fs::is_directory(dataset_dir))
    throw InputError(dataset_dir.string() + ": dataset folder not found");
  bool semantic = false;
  for (auto m : options.modes) semantic = semantic || m != TwoViewMode::kBaseline;
  RelposeExperiment ex;
  ex.dataset_dir = dataset_dir.string();
  for (auto m : options.modes) ex.modes.push_back(twoViewModeName(m));
  const ExperimentData data = readExperimentData(map, dataset_dir, options, semantic);
  ex.sequences = data.names;
  std::optional<HlocPairSource> hloc;
  if (options.hloc) hloc.emplace(*options.hloc);

  const size_t n_modes = options.modes.size(), n_jobs = data.jobs.size();
  ex.pairs.resize(n_jobs * n_modes);
  std::vector<double> ms_retrieval(n_jobs, 0);
  std::atomic<size_t> done{0};
  std::mutex progress_mutex;
  forEachJob(n_jobs, options.threads, [&](size_t j) {
    ms_retrieval[j] = runQuery(map, data, data.jobs[j], options, hloc ? &*hloc : nullptr, ex.modes,
                               &ex.pairs[j * n_modes]);
    const size_t d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(d, n_jobs);
    }
  });

  addStats(ex);
  ex.settings = experimentSettings(map, options, n_jobs);
  ex.threads = options.threads;
  ex.mean_ms_retrieval = ms_retrieval.empty() ? 0.0 : ErrorStats::of(ms_retrieval).mean;
  std::vector<double> per_pair;
  for (const auto& p : ex.pairs)
    if (p.map_frame_index >= 0) per_pair.push_back(p.ms_features + p.ms_matching + p.ms_pose);
  ex.mean_ms_pair = per_pair.empty() ? 0.0 : ErrorStats::of(per_pair).mean;
  ex.wall_seconds = wall.seconds();
  return ex;
}

std::vector<Table> RelposeExperiment::tables() const {
  std::vector<std::string> rows = sequences;
  rows.push_back("all");
  auto build = [&](const std::string& title,
                   const std::vector<std::pair<std::string, double RelposeModeStats::*>>& groups,
                   const std::vector<bool>& lower_is_better) {
    Table t;
    t.title = title;
    for (const auto& [g, field] : groups)
      for (const auto& m : modes) {
        t.groups.push_back(g);
        t.columns.push_back(m);
      }
    for (const auto& r : rows) {
      std::vector<double> v;
      for (const auto& [g, field] : groups)
        for (const auto& m : modes) {
          const RelposeModeStats* s = find(r, m);
          v.push_back(s ? s->*field : kNaN);
        }
      t.addRow(r, v);
    }
    for (size_t g = 0; g < groups.size(); ++g) t.markBest(groups[g].first, lower_is_better[g]);
    return t;
  };
  std::vector<Table> out;
  out.push_back(build("Relative pose error (deg)",
                      {{"error t (deg)", &RelposeModeStats::mean_heading_deg},
                       {"error R (deg)", &RelposeModeStats::mean_rotation_deg}},
                      {true, true}));
  out.push_back(build("Relative pose error over all pairs (deg)",
                      {{"median t, all pairs (deg)", &RelposeModeStats::median_all_heading_deg},
                       {"median R, all pairs (deg)", &RelposeModeStats::median_all_rotation_deg}},
                      {true, true}));
  out.push_back(build("Correct matches and success",
                      {{"avg correct match ratio", &RelposeModeStats::mean_correct_ratio},
                       {"success rate", &RelposeModeStats::estimated_rate}},
                      {false, false}));
  Table acc =
      build("Accuracy and rotation-only pairs",
            {{"accurate rate", &RelposeModeStats::accurate_rate},
             {"rotation-only error R (deg)", &RelposeModeStats::rotation_only_mean_rotation_deg}},
            {false, true});
  // The rotation-only pair count does not depend on the mode: one column.
  acc.groups.push_back("rotation-only");
  acc.columns.push_back("pairs");
  for (size_t r = 0; r < rows.size(); ++r) {
    const RelposeModeStats* s = modes.empty() ? nullptr : find(rows[r], modes.front());
    const double v = s ? s->rotation_only_pairs : kNaN;
    acc.cells[r].push_back({formatNumber(v), v, false});
  }
  out.push_back(acc);
  return out;
}

nlohmann::json RelposeExperiment::toJson() const {
  nlohmann::json st = nlohmann::json::array(), tj = nlohmann::json::array();
  for (const auto& s : stats) st.push_back(s.toJson());
  for (const auto& t : tables()) tj.push_back(t.toJson());
  return {{"dataset_dir", dataset_dir},
          {"sequences", sequences},
          {"modes", modes},
          {"settings", settings},
          {"pairs", pairs.size()},
          {"stats", st},
          {"timing",
           {{"threads", threads},
            {"wall_seconds", wall_seconds},
            {"mean_ms_retrieval_per_query", mean_ms_retrieval},
            {"mean_ms_per_pair", mean_ms_pair}}},
          {"tables", tj}};
}

std::string RelposeExperiment::toMarkdown() const { return tablesToMarkdown(tables()); }
std::string RelposeExperiment::toCsv() const { return tablesToLongCsv(tables()); }

std::string RelposeExperiment::pairsCsv() const {
  std::ostringstream o;
  o.precision(9);
  o << "sequence,query,map_frame,retrieval_score,mode,baseline_m,keypoints_query,keypoints_map,"
       "matches,inliers,estimated,rotation_only,pose_rotation_only,rotation_error_deg,"
       "heading_error_deg,correct,correct_ratio,accurate\n";
  for (const auto& p : pairs) {
    o << p.sequence << ',' << p.query << ',' << p.map_frame << ',' << p.retrieval_score << ','
      << p.mode << ',' << p.baseline_m << ',' << p.keypoints_query << ',' << p.keypoints_map << ','
      << p.matches << ',' << p.inliers << ',' << int(p.eval.estimated) << ','
      << int(p.eval.rotation_only) << ',' << int(p.pose_rotation_only) << ',';
    if (p.eval.estimated)
      o << p.eval.rotation_deg << ',' << p.eval.heading_deg;
    else
      o << ',';
    o << ',' << p.eval.num_correct << ',' << p.eval.correct_ratio << ',' << int(p.eval.accurate)
      << '\n';
  }
  return o.str();
}

std::string RelposeExperiment::hlocPairs() const {
  std::ostringstream o;
  const std::string first_mode = modes.empty() ? "" : modes.front();
  for (const auto& p : pairs)
    if (p.mode == first_mode && !p.map_frame.empty())
      o << p.sequence << '/' << p.query << ' ' << kMapSequenceName << '/' << p.map_frame << '\n';
  return o.str();
}

void writeRelposeTables(const RelposeExperiment& experiment, const fs::path& dir) {
  fs::create_directories(dir);
  writeFileAtomic(dir / "relpose.md", experiment.toMarkdown());
  writeFileAtomic(dir / "relpose.csv", experiment.toCsv());
  writeFileAtomic(dir / "relpose.json", experiment.toJson().dump(2) + "\n");
  writeFileAtomic(dir / "relpose_pairs.csv", experiment.pairsCsv());
  writeFileAtomic(dir / "hloc_pairs.txt", experiment.hlocPairs());
}

}  // namespace semloc
