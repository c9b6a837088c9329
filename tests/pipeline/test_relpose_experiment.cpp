// The relative-pose experiment on a tiny synthetic dataset (td_yaw, 4 frames, no changes) and a
// map of the survey frames (of 40) near them, made once per test binary run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "semloc/io/dataset.h"
#include "semloc/io/hloc_h5.h"
#include "semloc/io/image.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/pipeline/learned_rows.h"
#include "semloc/pipeline/relpose_experiment.h"
#include "semloc/synth/generator.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/cli.h"
#include "support/hloc_writer.h"
#include "support/survey_near.h"
#include "support/test_paths.h"
#include "support/xfeat_model.h"
#include "synth/synth_test_util.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

constexpr int kQueryFrames = 4;
constexpr int kSurveyFrames = 40;

struct RelposeFixture {
  fs::path dir, map_path;
  SparseMap map;

  RelposeFixture() {
    dir = fs::temp_directory_path() / ("semloc_relpose_fixture_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    // As `semloc synth --changes none --sequences td_yaw --frames 4 --map-frames 40
    // --stats-frames 0`.
    SynthOptions o = test::smallSynthOptions({"td_yaw"}, kQueryFrames, kSurveyFrames);
    o.changes = ChangeLevel::kNone;
    generateSynthDataset(o, dir / "data");
    // The map (as `semloc map build DATA/map_survey`), of the survey frames near the queries and
    // looking the same way: a small, fast map that covers them.
    SequenceSource src;
    src.dir = dir / "data" / kMapSequenceName;
    MapSequence seq = loadMapSequence(src);
    const SequenceData query = readSequence(dir / "data" / "td_yaw", {.require_groundtruth = true});
    seq.images = test::surveyImagesNear(seq.images, query, 1.5, 50);
    map = buildMap(seq, MapBuildOptions{}).map;
    map_path = dir / "full.map";
    saveMap(map_path, map);
  }
  ~RelposeFixture() {
    if (!std::getenv("SEMLOC_KEEP_TEST_DIRS")) fs::remove_all(dir);
  }
};

RelposeFixture& fixture() {
  static RelposeFixture f;
  return f;
}

RelposeExperiment run(int threads) {
  RelposeExperimentOptions o;
  o.threads = threads;
  return runRelposeExperiment(fixture().map, fixture().dir / "data", o);
}

// One test per fixture build (each test is its own process under ctest): accuracy, tables and
// thread-count invariance.
TEST(RelposeExperiment, BaselineEstimatesAccuratelyWithAnyThreadCount) {
  const RelposeExperiment ex = run(1);
  EXPECT_EQ(ex.sequences, (std::vector<std::string>{"td_yaw"}));
  EXPECT_EQ(ex.modes, (std::vector<std::string>{"baseline", "pre", "post", "weighted"}));
  const size_t M = ex.modes.size();  // columns per group in the tables
  ASSERT_EQ(ex.pairs.size(), M * kQueryFrames);
  for (const auto& p : ex.pairs) {
    EXPECT_FALSE(p.map_frame.empty()) << p.query;
    EXPECT_GT(p.retrieval_score, 0) << p.query;
    EXPECT_GT(p.baseline_m, 0) << p.query;
  }
  const RelposeModeStats* b = ex.find("td_yaw", "baseline");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->pairs, kQueryFrames);
  EXPECT_GE(b->estimated_rate, 0.75);
  EXPECT_LT(b->mean_rotation_deg, 3.0);
  EXPECT_GT(b->mean_correct_ratio, 0.5);
  // pre and post (static classes) on the same pairs. When written: both estimate 4 of 4, with
  // correct-match ratios 0.94 / 1.0, 30 / 23 matches per pair and mean rotation errors of
  // 4.0 / 4.9 deg (fewer, more clustered matches than the baseline's).
  for (const char* mode : {"pre", "post"}) {
    const RelposeModeStats* s = ex.find("td_yaw", mode);
    ASSERT_NE(s, nullptr);
    SCOPED_TRACE(s->toJson().dump());
    EXPECT_EQ(s->pairs, kQueryFrames);
    EXPECT_GE(s->estimated_rate, 0.75);
    EXPECT_GT(s->mean_correct_ratio, 0.8);
    EXPECT_GE(s->mean_matches, 15);
    EXPECT_LT(s->mean_rotation_deg, 8.0);
    EXPECT_LT(s->median_all_rotation_deg, 8.0);
  }
  // weighted (every match, weighed by its semantics) on the same pairs: about the baseline
  // (when written: mean rotation error 3.1 deg).
  const RelposeModeStats* w = ex.find("td_yaw", "weighted");
  ASSERT_NE(w, nullptr);
  SCOPED_TRACE(w->toJson().dump());
  EXPECT_EQ(w->pairs, kQueryFrames);
  EXPECT_GE(w->estimated_rate, 0.75);
  EXPECT_LT(w->mean_rotation_deg, 6.0);
  EXPECT_EQ(w->mean_matches, b->mean_matches);  // the baseline's matches, none discarded
  // The pooled row equals the only sequence's.
  const RelposeModeStats* all = ex.find("all", "baseline");
  ASSERT_NE(all, nullptr);
  EXPECT_EQ(all->pairs, b->pairs);
  EXPECT_EQ(all->mean_rotation_deg, b->mean_rotation_deg);

  const auto tables = ex.tables();
  ASSERT_EQ(tables.size(), 4u);
  EXPECT_EQ(tables[0].row_names, (std::vector<std::string>{"td_yaw", "all"}));
  EXPECT_EQ(tables[0].columnLabel(0), "error t (deg): baseline");
  EXPECT_EQ(tables[0].columnLabel(M + 2), "error R (deg): post");
  EXPECT_EQ(tables[0].columnLabel(M + 3), "error R (deg): weighted");
  EXPECT_EQ(tables[0].cells[0][M].value, b->mean_rotation_deg);
  EXPECT_EQ(tables[1].columnLabel(0), "median t, all pairs (deg): baseline");
  EXPECT_EQ(tables[1].cells[0][0].value, b->median_all_heading_deg);
  EXPECT_EQ(tables[1].cells[0][M].value, b->median_all_rotation_deg);
  EXPECT_EQ(tables[2].cells[0][M].value, b->estimated_rate);
  EXPECT_EQ(tables[2].cells[0][0].value, b->mean_correct_ratio);
  EXPECT_EQ(tables[3].columns.back(), "pairs");
  EXPECT_EQ(tables[3].cells[0].back().value, b->rotation_only_pairs);
  // Best marks: within each group of M modes, the best is marked (ties: all equal ones).
  for (const Table& t : tables)
    for (size_t g = 0; g + M <= 2 * M; g += M) {
      int marked = 0, finite = 0;
      for (size_t c = g; c < g + M; ++c) {
        marked += t.cells[0][c].best;
        finite += std::isfinite(t.cells[0][c].value);
      }
      if (finite >= 2) {
        EXPECT_GE(marked, 1) << t.title << " group " << g / M;
      }
    }

  const RelposeExperiment three = run(3);
  EXPECT_EQ(ex.pairsCsv(), three.pairsCsv());
  EXPECT_EQ(ex.toCsv(), three.toCsv());
  EXPECT_EQ(ex.toMarkdown(), three.toMarkdown());
}

// The learned rows: XFeat with mutual nearest neighbours on the pairs the map's retrieval picks.
TEST(RelposeExperiment, LearnedRowsUseTheSamePairs) {
  SEMLOC_REQUIRE_XFEAT();
  const RelposeExperiment classical = run(1);
  RelposeExperimentOptions o;
  o.threads = 2;
  o.two_view.matcher = MatcherOptions::mutualNearest();
  o.pair_extractor = ExtractorOptions::xfeat(0, test::xfeatModel().string());
  o.modes = {TwoViewMode::kBaseline, TwoViewMode::kPre, TwoViewMode::kPost};  // as the demo's
  const RelposeExperiment learned = runRelposeExperiment(fixture().map, fixture().dir / "data", o);
  ASSERT_EQ(learned.pairs.size(), 3u * kQueryFrames);
  for (const auto& lp : learned.pairs) {  // the classical pair of the same query and mode
    const auto same = std::find_if(classical.pairs.begin(), classical.pairs.end(), [&](auto& cp) {
      return cp.query == lp.query && cp.mode == lp.mode;
    });
    ASSERT_NE(same, classical.pairs.end()) << lp.query << " " << lp.mode;
    EXPECT_EQ(lp.map_frame, same->map_frame);
  }
  const RelposeModeStats* b = learned.find("all", "baseline");
  ASSERT_NE(b, nullptr);
  EXPECT_GT(b->mean_matches, 100);
  EXPECT_EQ(pairExtractorName(learned), "xfeat");
  const Table t = learnedComparisonTable(classical, learned);
  const std::string c = pairExtractorName(classical);
  EXPECT_EQ(t.row_names,
            (std::vector<std::string>{c + " baseline", c + " pre", c + " post", c + " weighted",
                                      "xfeat baseline", "xfeat pre", "xfeat post"}));
  EXPECT_EQ(t.cells[4][5].value, b->mean_matches);
}

// The modes of a pair share the whole-image matches (TwoViewPairCache): post and weighted
// after baseline give what they give alone, where each makes its own.
TEST(RelposeExperiment, ModesThatShareTheirMatchesGiveWhatTheyGiveAlone) {
  auto runModes = [](std::vector<TwoViewMode> modes) {
    RelposeExperimentOptions o;
    o.threads = 1;
    o.modes = std::move(modes);
    return runRelposeExperiment(fixture().map, fixture().dir / "data", o);
  };
  const RelposeExperiment together =
      runModes({TwoViewMode::kBaseline, TwoViewMode::kPost, TwoViewMode::kWeighted});
  for (const TwoViewMode mode : {TwoViewMode::kPost, TwoViewMode::kWeighted}) {
    const RelposeExperiment alone = runModes({mode});
    ASSERT_EQ(alone.pairs.size(), static_cast<size_t>(kQueryFrames));
    for (const auto& a : alone.pairs) {
      SCOPED_TRACE(a.query + " " + a.mode);
      const auto t = std::find_if(together.pairs.begin(), together.pairs.end(),
                                  [&](auto& p) { return p.query == a.query && p.mode == a.mode; });
      ASSERT_NE(t, together.pairs.end());
      EXPECT_EQ(t->map_frame, a.map_frame);
      EXPECT_EQ(t->matches, a.matches);
      EXPECT_EQ(t->inliers, a.inliers);
      EXPECT_EQ(t->eval.estimated, a.eval.estimated);
      EXPECT_EQ(t->eval.num_correct, a.eval.num_correct);
      if (a.eval.estimated) {
        EXPECT_EQ(t->eval.rotation_deg, a.eval.rotation_deg);
      }
      EXPECT_GT(t->ms_matching, 0);  // the shared matching's time, reported by each mode
    }
  }
  const RelposeModeStats* post = together.find("all", "post");
  ASSERT_NE(post, nullptr);
  EXPECT_GT(post->mean_matches, 0);
}

// Writes semloc's own baseline features and matches of the experiment's pairs as hloc's files
// (names relative to the dataset folder, as in hloc_pairs.txt).
void writeOwnMatchesAsHloc(const RelposeExperiment& ex, const fs::path& features,
                           const fs::path& matches) {
  const SparseMap& map = fixture().map;
  const fs::path data = fixture().dir / "data";
  test::HlocWriter fw(features), mw(matches);
  std::set<std::string> written;
  const auto extractor = createExtractor(map.extractor);
  for (const auto& p : ex.pairs) {
    if (p.mode != "baseline" || p.map_frame.empty()) continue;
    TwoViewImage q, r;
    q.gray = loadGray(data / p.sequence / p.query);
    r.gray = loadGray(data / kMapSequenceName / p.map_frame);
    q.camera = r.camera = map.camera;
    const Features qf = extractor->extract(q.gray, cv::Mat());
    Features rf;
    if (map.keep == "all") {
      rf.keypoints = map.frames[p.map_frame_index].keypoints;
      rf.descriptors = map.frames[p.map_frame_index].descriptors;
      rf.norm = map.descriptor_norm;
    } else {
      rf = extractor->extract(r.gray, cv::Mat());
    }
    q.unmasked = &qf;
    r.unmasked = &rf;
    TwoViewOptions o;
    o.extractor = map.extractor;
    const TwoViewResult res = runTwoView(q, r, map.classes, o);
    const std::string qn = p.sequence + "/" + p.query, rn = kMapSequenceName + ("/" + p.map_frame);
    for (const auto& [name, f] : {std::pair{qn, &res.features0}, std::pair{rn, &res.features1}}) {
      if (!written.insert(name).second) continue;
      std::vector<cv::Point2f> pts;
      for (const auto& k : f->keypoints) pts.push_back(k.pt);
      fw.features(name, pts, {q.gray.cols, q.gray.rows});
    }
    std::vector<int> m0(res.features0.size(), -1);
    for (const auto& m : res.matches) m0[m.queryIdx] = m.trainIdx;
    mw.matches(qn, rn, m0);
  }
}

// hloc's files holding semloc's own matches reproduce semloc's baseline and post exactly.
TEST(RelposeExperiment, HlocMatchesReproduceSemlocsOwnPairs) {
  if (!hlocSupport()) GTEST_SKIP() << "built without HDF5 (scripts/dev installs libhdf5-dev)";
  test::TempDir tmp;
  RelposeExperimentOptions o;
  o.threads = 2;
  o.modes = {TwoViewMode::kBaseline, TwoViewMode::kPost};
  const RelposeExperiment own = runRelposeExperiment(fixture().map, fixture().dir / "data", o);
  writeOwnMatchesAsHloc(own, tmp / "features.h5", tmp / "matches.h5");
  o.hloc = HlocMatchFiles{tmp / "features.h5", tmp / "matches.h5"};
  const RelposeExperiment ext = runRelposeExperiment(fixture().map, fixture().dir / "data", o);
  ASSERT_EQ(ext.pairs.size(), own.pairs.size());
  int with_matches = 0;
  for (size_t i = 0; i < ext.pairs.size(); ++i) {
    const auto &a = own.pairs[i], &b = ext.pairs[i];
    EXPECT_EQ(a.map_frame, b.map_frame);
    EXPECT_EQ(a.matches, b.matches) << i;
    EXPECT_EQ(a.inliers, b.inliers) << i;
    EXPECT_EQ(a.eval.estimated, b.eval.estimated) << i;
    EXPECT_NEAR(a.eval.rotation_deg, b.eval.rotation_deg, 1e-9) << i;
    with_matches += a.matches > 0;
  }
  EXPECT_GT(with_matches, 0);
  EXPECT_EQ(ext.settings["matches"]["source"], "hloc");
  // hloc_pairs.txt: one line per query frame with a retrieved map frame.
  writeRelposeTables(own, tmp / "tables");
  const std::string pairs = readFile(tmp / "tables" / "hloc_pairs.txt");
  EXPECT_EQ(static_cast<size_t>(std::count(pairs.begin(), pairs.end(), '\n')),
            own.pairs.size() / 2);
  EXPECT_NE(pairs.find("td_yaw/gray/"), std::string::npos);
  EXPECT_NE(pairs.find(" map_survey/gray/"), std::string::npos);
  // pre and the pair extractor are refused with hloc's matches.
  o.modes = {TwoViewMode::kPre};
  EXPECT_THROW(runRelposeExperiment(fixture().map, fixture().dir / "data", o), OptionError);
}

TEST(RelposeExperiment, FilesCommandLineAndBadInput) {
  test::TempDir tmp;
  RelposeExperimentOptions o;
  o.modes = {TwoViewMode::kBaseline};
  o.max_frames = 2;
  const RelposeExperiment ex = runRelposeExperiment(fixture().map, fixture().dir / "data", o);
  EXPECT_EQ(ex.pairs.size(), 2u);
  EXPECT_EQ(ex.pairs.front().query, "gray/" + fs::path(ex.pairs.front().query).filename().string());
  writeRelposeTables(ex, tmp / "out");
  for (const char* f : {"relpose.md", "relpose.csv", "relpose.json", "relpose_pairs.csv"})
    EXPECT_TRUE(fs::exists(tmp / "out" / f)) << f;
  const auto j = nlohmann::json::parse(readFile(tmp / "out" / "relpose.json"));
  EXPECT_EQ(j["stats"].size(), 2u);  // td_yaw and all, one mode
  EXPECT_EQ(j["tables"].size(), 4u);
  EXPECT_GT(j["timing"]["mean_ms_per_pair"].get<double>(), 0);
  const std::string pairs = readFile(tmp / "out" / "relpose_pairs.csv");
  EXPECT_EQ(pairs.rfind("sequence,query,map_frame,retrieval_score,mode,", 0), 0u) << pairs;
  EXPECT_EQ(std::count(pairs.begin(), pairs.end(), '\n'), 3);

  o.sequences = {"td_nothere"};
  EXPECT_THROW(runRelposeExperiment(fixture().map, fixture().dir / "data", o), InputError);
  o.sequences = {};
  o.max_frames = -1;
  EXPECT_THROW(runRelposeExperiment(fixture().map, fixture().dir / "data", o), OptionError);

  const auto& f = fixture();
  const auto r = test::runCli("eval --relpose --map " + f.map_path.string() + " --dataset " +
                              (f.dir / "data").string() + " --sequences td_yaw --max-frames 2 " +
                              "--threads 2 --out " + (tmp / "res").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("**Relative pose error (deg)**"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| td_yaw |"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(tmp / "res" / "relpose_pairs.csv"));
  // Exactly one form.
  const auto both = test::runCli("eval --relpose --runs " + tmp.path().string() + " --dataset " +
                                 (f.dir / "data").string());
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.output.find("exactly one of"), std::string::npos) << both.output;
  const auto no_map = test::runCli("eval --relpose --dataset " + (f.dir / "data").string());
  EXPECT_EQ(no_map.code, 2);
  EXPECT_NE(no_map.output.find("--relpose needs --map and --dataset"), std::string::npos)
      << no_map.output;
}

}  // namespace
}  // namespace semloc
