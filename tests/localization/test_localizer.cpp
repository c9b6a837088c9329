// Relocalizer tests on a small synthetic dataset (640x480, `--changes none`): a map built from
// the survey frames that look at td_yaw's wall, and td_yaw's query frames. The dataset and the
// map are made once per test binary run and shared by every test here.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "semloc/io/dataset.h"
#include "semloc/io/image.h"
#include "semloc/localization/sequence_localizer.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/synth/generator.h"
#include "semloc/util/error.h"
#include "semloc/util/random.h"
#include "support/cli.h"
#include "support/survey_near.h"
#include "support/test_paths.h"
#include "synth/synth_test_util.h"

namespace semloc {
namespace {

constexpr int kQueryFrames = 12;
constexpr int kSurveyFrames = 60;

// The shared fixture: dataset, map and the query sequence.
struct LocalizationFixture {
  std::filesystem::path dir;
  std::filesystem::path map_path;
  SparseMap map;
  SequenceData query;
  std::optional<DetectionSet> detections;

  LocalizationFixture() {
    dir = std::filesystem::temp_directory_path() /
          ("semloc_localization_fixture_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    SynthOptions o = test::smallSynthOptions({"td_yaw"}, kQueryFrames, kSurveyFrames);
    o.changes = ChangeLevel::kNone;
    generateSynthDataset(o, dir);
    query = readSequence(dir / "td_yaw", {.require_groundtruth = true});
    detections = query.detections;
    // The map: survey frames near the queries and looking the same way (a small, fast map).
    SequenceSource src;
    src.dir = dir / kMapSequenceName;
    MapSequence seq = loadMapSequence(src);
    seq.images = test::surveyImagesNear(seq.images, query, 1.2, 50);
    MapBuildOptions mo;
    map = buildMap(seq, mo).map;
    map_path = dir / "td_yaw.map";
    saveMap(map_path, map);
  }
  ~LocalizationFixture() {
    if (!std::getenv("SEMLOC_KEEP_TEST_DIRS")) std::filesystem::remove_all(dir);
  }
};

LocalizationFixture& fixture() {
  static LocalizationFixture f;
  return f;
}

SequenceLocalization run(LocalizationMode mode, int threads, uint64_t seed = 0) {
  LocalizerOptions o;
  o.mode = mode;
  o.seed = seed;
  const Localizer loc(fixture().map, o);
  const auto& f = fixture();
  return localizeSequence(loc, f.query, f.detections ? &*f.detections : nullptr, threads);
}

std::string trajectoryText(const SequenceLocalization& s) {
  std::ostringstream o;
  o.precision(17);
  for (const auto& p : s.trajectory()) o << p.timestamp_ns << " " << p.T_world_cam.matrix() << "\n";
  return o.str();
}

TEST(Localization, ModeNamesAndOptionChecks) {
  for (const auto& n : localizationModeNames())
    EXPECT_EQ(localizationModeName(localizationModeFromName(n)), n);
  EXPECT_THROW(localizationModeFromName("semantics"), OptionError);
  LocalizerOptions o;
  EXPECT_NO_THROW(o.Check());
  o.min_inliers = 3;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.fallback_inliers = 5;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.candidates = 0;
  EXPECT_THROW(o.Check(), OptionError);
}

// The accuracy check (none changes): >= 95% within 0.3 m / 5 deg, medians < 3 cm and
// 0.5 deg, in baseline and semantic-fallback.
TEST(Localization, BaselineAndFallbackAccurateWithoutChanges) {
  ASSERT_GT(fixture().map.landmarks.size(), 100u);
  for (LocalizationMode mode : {LocalizationMode::kBaseline, LocalizationMode::kSemanticFallback}) {
    const SequenceLocalization s = run(mode, 2);
    const LocalizationSummary sum = summarize(s);
    SCOPED_TRACE(localizationModeName(mode) + ": " + sum.toText());
    ASSERT_EQ(sum.with_groundtruth, kQueryFrames);
    EXPECT_GE(sum.success_rate, 0.95);
    EXPECT_EQ(sum.confidently_wrong, 0);
    EXPECT_LT(sum.median_error_m, 0.03);
    EXPECT_LT(sum.median_error_deg, 0.5);
  }
}

TEST(Localization, SemanticModesRunAndReportTheirMatchSet) {
  for (LocalizationMode mode : {LocalizationMode::kSemantic, LocalizationMode::kExcludeMovable}) {
    const SequenceLocalization s = run(mode, 2);
    const LocalizationSummary sum = summarize(s);
    SCOPED_TRACE(localizationModeName(mode) + ": " + sum.toText());
    // The paper's mode alone is not asserted accurate here: few static boxes per frame, and
    // look-alike objects elsewhere in the module (see docs/RESULTS.md).
    if (mode == LocalizationMode::kExcludeMovable) {
      EXPECT_EQ(sum.confidently_wrong, 0);
    }
    for (const auto& f : s.frames) {
      EXPECT_EQ(f.result.match_set,
                mode == LocalizationMode::kSemantic ? "semantic" : "non-movable");
      EXPECT_LE(f.result.candidates, 20);
    }
    if (mode == LocalizationMode::kExcludeMovable) {
      EXPECT_GE(sum.success_rate, 0.9);
    }
  }
}

TEST(Localization, SameResultsForOneAndFourThreadsAndTheSameSeed) {
  const SequenceLocalization a = run(LocalizationMode::kSemanticFallback, 1, 7);
  const SequenceLocalization b = run(LocalizationMode::kSemanticFallback, 4, 7);
  const SequenceLocalization c = run(LocalizationMode::kSemanticFallback, 1, 7);
  EXPECT_EQ(a.framesCsv(false), b.framesCsv(false));
  EXPECT_EQ(trajectoryText(a), trajectoryText(b));
  EXPECT_EQ(a.framesCsv(false), c.framesCsv(false));
  EXPECT_EQ(trajectoryText(a), trajectoryText(c));
}

// `semloc localize` loads only the keypoints with landmarks (MapLoadOptions): every mode gives
// the same trajectory, inliers and match sets as with the whole map, also when the map's
// descriptors are released as the localizer indexes them (ReleaseMapDescriptors).
TEST(Localization, LandmarkKeypointsOnlyMapGivesTheSameResults) {
  MapLoadOptions lo;
  lo.landmark_keypoints_only = true;
  const SparseMap small = loadMap(fixture().map_path, lo);
  size_t kept = 0, all = 0;
  for (size_t i = 0; i < small.frames.size(); ++i) {
    kept += small.frames[i].size();
    all += fixture().map.frames.at(i).size();
  }
  ASSERT_LT(kept, all);
  const auto& f = fixture();
  for (LocalizationMode mode :
       {LocalizationMode::kBaseline, LocalizationMode::kSemantic,
        LocalizationMode::kSemanticFallback, LocalizationMode::kSemanticWeighted,
        LocalizationMode::kExcludeMovable}) {
    SCOPED_TRACE(localizationModeName(mode));
    LocalizerOptions o;
    o.mode = mode;
    const SequenceLocalization whole = run(mode, 2);
    const SequenceLocalization compact =
        localizeSequence(Localizer(small, o), f.query, f.detections ? &*f.detections : nullptr, 2);
    EXPECT_EQ(trajectoryText(compact), trajectoryText(whole));
    ASSERT_EQ(compact.frames.size(), whole.frames.size());
    for (size_t i = 0; i < whole.frames.size(); ++i) {
      EXPECT_EQ(compact.frames[i].result.inliers, whole.frames[i].result.inliers) << i;
      EXPECT_EQ(compact.frames[i].result.match_set, whole.frames[i].result.match_set) << i;
    }
    EXPECT_GT(summarize(whole).localized, 0);
    // What cmd_localize does: the map's descriptors released as the indexes are built.
    SparseMap lean_map = small;
    const Localizer lean(lean_map, o, ReleaseMapDescriptors{});
    for (const MapFrame& mf : lean_map.frames) EXPECT_TRUE(mf.descriptors.empty());
    const SequenceLocalization released =
        localizeSequence(lean, f.query, f.detections ? &*f.detections : nullptr, 2);
    EXPECT_EQ(trajectoryText(released), trajectoryText(whole));
    ASSERT_EQ(released.frames.size(), whole.frames.size());
    for (size_t i = 0; i < whole.frames.size(); ++i)
      EXPECT_EQ(released.frames[i].result.inliers, whole.frames[i].result.inliers) << i;
  }
}

TEST(Localization, LibraryApiSingleImageAndBadInput) {
  const auto& f = fixture();
  LocalizerOptions fo;
  fo.mode = LocalizationMode::kBaseline;
  const Localizer loc(f.map, fo);
  const SequenceFrame& q = f.query.frames[kQueryFrames / 2];
  const cv::Mat gray = loadGray(q.image);
  const LocalizationResult r = loc.localize(gray, f.detections->find(q.key));
  EXPECT_TRUE(r.success);
  EXPECT_GE(r.inliers, 10);
  EXPECT_LT((r.T_world_cam.translation() - q.T_world_cam->translation()).norm(), 0.1);
  EXPECT_GT(r.ms.total, 0);
  // The same call again gives the same pose (seeded).
  const LocalizationResult r2 = loc.localize(gray, f.detections->find(q.key));
  EXPECT_TRUE(r2.T_world_cam.isApprox(r.T_world_cam, 0));
  // An image of another size is refused; an empty image too.
  cv::Mat small;
  cv::resize(gray, small, {gray.cols / 2, gray.rows / 2});
  EXPECT_THROW(loc.localize(small, {}), InputError);
  EXPECT_THROW(loc.localize(cv::Mat(), {}), OptionError);
  // No detections: semantic finds nothing to use and fails cleanly.
  LocalizerOptions so;
  so.mode = LocalizationMode::kSemantic;
  const Localizer semantic(f.map, so);
  const LocalizationResult none = semantic.localize(gray, {});
  EXPECT_FALSE(none.success);
  EXPECT_EQ(none.keypoints, 0);
}

TEST(Localization, KeepMatchesFillsThePictureFieldsOnlyWhenAsked) {
  const auto& f = fixture();
  const SequenceFrame& q = f.query.frames[kQueryFrames / 2];
  const cv::Mat gray = loadGray(q.image);
  const std::vector<Detection> dets = f.detections->find(q.key);
  for (LocalizationMode mode : {LocalizationMode::kBaseline, LocalizationMode::kSemanticFallback}) {
    SCOPED_TRACE(localizationModeName(mode));
    LocalizerOptions o;
    o.mode = mode;
    const LocalizationResult plain = Localizer(f.map, o).localize(gray, dets);
    EXPECT_TRUE(plain.query_keypoints.empty());
    EXPECT_EQ(plain.best_frame, -1);
    EXPECT_TRUE(plain.frame_matches.empty());
    o.keep_matches = true;
    const LocalizationResult r = Localizer(f.map, o).localize(gray, dets);
    // The same result otherwise.
    EXPECT_EQ(r.inliers, plain.inliers);
    EXPECT_TRUE(r.T_world_cam.isApprox(plain.T_world_cam, 0));
    ASSERT_TRUE(r.success);
    ASSERT_EQ(static_cast<int>(r.query_keypoints.size()), r.keypoints);
    ASSERT_GE(r.best_frame, 0);
    ASSERT_LT(r.best_frame, static_cast<int>(f.map.frames.size()));
    const MapFrame& mf = f.map.frames[r.best_frame];
    // The best frame sees the same place: its camera is near the query's.
    EXPECT_LT((mf.T_world_cam.translation() - q.T_world_cam->translation()).norm(), 1.5);
    int inliers = 0, last_query = -1;
    for (const FrameMatch& m : r.frame_matches) {
      ASSERT_GE(m.query, 0);
      ASSERT_LT(m.query, r.keypoints);
      ASSERT_GE(m.map_keypoint, 0);
      ASSERT_LT(m.map_keypoint, static_cast<int>(mf.size()));
      EXPECT_GE(mf.landmark[m.map_keypoint], 0);
      EXPECT_GE(m.query, last_query);
      last_query = m.query;
      inliers += m.inlier;
    }
    EXPECT_GE(inliers, 10);
    EXPECT_LE(inliers, static_cast<int>(r.frame_matches.size()));
  }
}

using test::CliResult;
using test::runCli;

TEST(Localization, CliWritesTrajectoryAndFrames) {
  const auto& f = fixture();
  test::TempDir tmp;
  const auto out = tmp / "out";
  const CliResult r = runCli("localize --map " + f.map_path.string() + " --sequence " +
                             (f.dir / "td_yaw").string() +
                             " --mode semantic-fallback --threads 2 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("within 0.3 m / 5 deg"), std::string::npos) << r.output;
  const Trajectory t = readTrajectory(out / "trajectory.txt");
  EXPECT_GE(t.size(), static_cast<size_t>(kQueryFrames * 9 / 10));
  std::ifstream csv(out / "frames.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("timestamp_ns,key,success,keypoints,candidates,matches,inliers,rms_px,"
                         "match_set",
                         0),
            0u);
  EXPECT_NE(header.find("ms_ransac"), std::string::npos);
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, kQueryFrames);
  EXPECT_TRUE(std::filesystem::exists(out / "summary.json"));
  // Bad mode and missing map: exit code 2 with a message.
  const CliResult bad = runCli("localize --map " + f.map_path.string() + " --sequence " +
                               (f.dir / "td_yaw").string() + " --mode paper --out " + out.string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  const CliResult missing =
      runCli("localize --map " + (tmp / "none.map").string() + " --sequence " +
             (f.dir / "td_yaw").string() + " --out " + out.string());
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.map"), std::string::npos) << missing.output;
}

// --brute-force: exact matching from the CLI, recorded in the run's settings; the fixture's
// unchanged scene still localizes (issue 13's time per query: about 4x faster matching).
TEST(Localization, CliBruteForceMatchingLocalizes) {
  const auto& f = fixture();
  test::TempDir tmp;
  const auto out = tmp / "out";
  const CliResult r = runCli("localize --map " + f.map_path.string() + " --sequence " +
                             (f.dir / "td_yaw").string() + " --brute-force --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GE(readTrajectory(out / "trajectory.txt").size(),
            static_cast<size_t>(kQueryFrames * 9 / 10));
  std::ifstream in(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary.at("settings").at("brute_force"), true) << summary.dump();
}

// One Localizer shared by eight threads (std::thread, not the sequence localizer's pool) over
// 36 queries (each frame with three seeds): every result is the one-thread result, pose to the
// last bit. Also run under TSan (scripts/dev sanitize).
TEST(LocalizerConcurrency, EightThreadsShareOneLocalizerWithOneThreadsResults) {
  const auto& f = fixture();
  LocalizerOptions o;
  o.mode = LocalizationMode::kSemanticFallback;
  const Localizer loc(f.map, o);
  std::vector<cv::Mat> images;
  for (const auto& q : f.query.frames) images.push_back(loadGray(q.image));
  const int queries = 3 * static_cast<int>(images.size());
  auto query = [&](int i) {
    const SequenceFrame& q = f.query.frames[i % images.size()];
    return loc.localize(images[i % images.size()], f.detections->find(q.key),
                        uint64_t{17} + static_cast<uint64_t>(i / images.size()));
  };
  std::vector<LocalizationResult> one(queries), eight(queries);
  for (int i = 0; i < queries; ++i) one[i] = query(i);
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < 8; ++t)
    pool.emplace_back([&] {
      for (int i; (i = next.fetch_add(1)) < queries;) eight[i] = query(i);
    });
  for (auto& t : pool) t.join();
  int successes = 0;
  for (int i = 0; i < queries; ++i) {
    SCOPED_TRACE("query " + std::to_string(i));
    successes += one[i].success;
    EXPECT_EQ(one[i].success, eight[i].success);
    EXPECT_EQ(one[i].keypoints, eight[i].keypoints);
    EXPECT_EQ(one[i].candidates, eight[i].candidates);
    EXPECT_EQ(one[i].matches, eight[i].matches);
    EXPECT_EQ(one[i].inliers, eight[i].inliers);
    EXPECT_EQ(one[i].match_set, eight[i].match_set);
    EXPECT_EQ(one[i].rms_px, eight[i].rms_px);
    EXPECT_TRUE(one[i].T_world_cam.matrix() == eight[i].T_world_cam.matrix());
  }
  EXPECT_GE(successes, queries * 3 / 4);  // the comparison is between real localizations
}

}  // namespace
}  // namespace semloc
