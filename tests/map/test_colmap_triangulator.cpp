// COLMAP's own triangulation of semloc's features (issue 17): a small synthetic survey with known
// poses is written as a COLMAP model (poses, no points) and a COLMAP database (semloc's keypoints
// and, as verified matches, the pairs of semloc's own map's tracks); Debian's `colmap
// point_triangulator` triangulates it, `map from-colmap` imports the result, and the held-out
// query frames localize against it with the success rate of semloc's own map within 5 points.
// Skips with a message when colmap is not installed. Measured when written (COLMAP 3.8): semloc's
// map 473 landmarks, 20/20 localized; COLMAP's 473 points, 173 landmarks after from-colmap's
// re-association, 19/20 (the same on repeated runs). About 20 s on the shared 2-core machine.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <map>

#include "semloc/io/colmap_database.h"
#include "semloc/io/colmap_model.h"
#include "semloc/localization/sequence_localizer.h"
#include "semloc/map/colmap_map.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_sequence.h"
#include "support/cli.h"
#include "support/colmap_db_writer.h"
#include "support/survey_near.h"
#include "support/test_paths.h"
#include "synth/synth_test_util.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

constexpr int kQueryFrames = 20;  // one frame = 5 points
constexpr int kSurveyFrames = 60;

// The model COLMAP starts from: semloc's camera and poses, every keypoint a 2D point with no
// 3D point, no points.
ColmapModel knownPoseModel(const SparseMap& map) {
  ColmapModel m = mapToColmap(map);
  m.points.clear();
  for (auto& [id, im] : m.images)
    for (auto& p : im.points) p.point3d_id = -1;
  return m;
}

// The database: camera 1, image i + 1 per frame, its keypoints (COLMAP's convention), and for
// each pair of frames the matches of every two observations of a landmark.
void writeDatabase(const SparseMap& map, const ColmapModel& model, const fs::path& path) {
  test::ColmapDbWriter w(path);
  const ColmapCamera& cam = model.cameras.begin()->second;
  w.camera(1, 1, static_cast<int>(cam.width), static_cast<int>(cam.height), cam.params);
  for (size_t f = 0; f < map.frames.size(); ++f) {
    const int id = static_cast<int>(f + 1);
    w.image(id, map.frames[f].name, 1);
    cv::Mat kp(static_cast<int>(map.frames[f].size()), 2, CV_32F);
    for (int k = 0; k < kp.rows; ++k) {
      kp.at<float>(k, 0) = map.frames[f].keypoints[k].pt.x + 0.5f;
      kp.at<float>(k, 1) = map.frames[f].keypoints[k].pt.y + 0.5f;
    }
    w.features(id, kp, cv::Mat(0, 128, CV_8U));
  }
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> pairs;
  for (const auto& l : map.landmarks)
    for (size_t i = 0; i < l.observations.size(); ++i)
      for (size_t j = i + 1; j < l.observations.size(); ++j) {
        Observation a = l.observations[i], b = l.observations[j];
        if (a.frame == b.frame) continue;
        if (a.frame > b.frame) std::swap(a, b);  // one entry per unordered pair
        pairs[{a.frame, b.frame}].push_back({a.keypoint, b.keypoint});
      }
  for (const auto& [fr, m] : pairs) {
    cv::Mat mat(static_cast<int>(m.size()), 2, CV_32S);
    for (int r = 0; r < mat.rows; ++r) {
      mat.at<int>(r, 0) = m[r].first;
      mat.at<int>(r, 1) = m[r].second;
    }
    w.matches(fr.first + 1, fr.second + 1, mat);
  }
}

LocalizationSummary localizeAll(const SparseMap& map, const SequenceData& query) {
  LocalizerOptions o;
  o.mode = LocalizationMode::kBaseline;  // the maps carry no labels
  const Localizer loc(map, o);
  return summarize(localizeSequence(loc, query, nullptr, 2));
}

TEST(ColmapTriangulator, TriangulatedMapLocalizesLikeSemlocsOwn) {
  if (test::runCommand("command -v colmap >/dev/null 2>&1").code != 0)
    GTEST_SKIP() << "colmap not installed (apt-get install colmap); skipping point_triangulator";
  if (!colmapDatabaseSupport()) GTEST_SKIP() << "built without SQLite (libsqlite3-dev)";
  test::TempDir tmp;
  SynthOptions o = test::smallSynthOptions({"td_yaw"}, kQueryFrames, kSurveyFrames);
  o.changes = ChangeLevel::kNone;
  generateSynthDataset(o, tmp / "data");
  const SequenceData query = readSequence(tmp / "data" / "td_yaw", {.require_groundtruth = true});
  SequenceSource src;
  src.dir = tmp / "data" / kMapSequenceName;
  MapSequence seq = loadMapSequence(src);
  seq.images = test::surveyImagesNear(seq.images, query, 1.2, 50);
  const SparseMap own = buildMap(seq, MapBuildOptions{}).map;
  ASSERT_GT(own.landmarks.size(), 100u);

  const ColmapModel in = knownPoseModel(own);
  writeColmapText(tmp / "in", in);
  writeDatabase(own, in, tmp / "database.db");
  fs::create_directories(tmp / "out");
  const auto r = test::runCommand(
      "QT_QPA_PLATFORM=offscreen colmap point_triangulator --database_path '" +
      (tmp / "database.db").string() + "' --image_path '" + src.dir.string() + "' --input_path '" +
      (tmp / "in").string() + "' --output_path '" + (tmp / "out").string() +
      "' --Mapper.ba_refine_focal_length 0 --Mapper.ba_refine_principal_point 0"
      " --Mapper.ba_refine_extra_params 0 --Mapper.min_num_matches 4"
      " --Mapper.tri_ignore_two_view_tracks 0 2>&1");
  ASSERT_EQ(r.code, 0) << r.output;
  const ColmapModel out = readColmapModel(tmp / "out");
  ASSERT_EQ(out.images.size(), own.frames.size());
  // The poses were kept.
  for (const auto& [id, im] : out.images) {
    const ColmapImage& given = in.images.at(id);
    EXPECT_LT((im.t_cam_world - given.t_cam_world).norm(), 1e-6) << im.name;
    EXPECT_LT(im.q_cam_world.angularDistance(given.q_cam_world), 1e-6) << im.name;
  }
  EXPECT_GT(out.points.size(), own.landmarks.size() / 2);

  const SparseMap colmap = mapFromColmap(out, src.dir, ColmapImportOptions{}).map;
  const LocalizationSummary own_sum = localizeAll(own, query);
  const LocalizationSummary colmap_sum = localizeAll(colmap, query);
  const double own_rate = own_sum.success_rate, colmap_rate = colmap_sum.success_rate;
  SCOPED_TRACE("semloc's map: " + std::to_string(own.frames.size()) + " frames, " +
               std::to_string(own.landmarks.size()) + " landmarks: " + own_sum.toText() +
               "\nCOLMAP's: " + std::to_string(out.points.size()) + " points, " +
               std::to_string(colmap.landmarks.size()) + " landmarks: " + colmap_sum.toText());
  std::cout << "semloc's map " << own.landmarks.size() << " landmarks, success " << own_rate
            << "; COLMAP's " << out.points.size() << " points, " << colmap.landmarks.size()
            << " landmarks, success " << colmap_rate << "\n";
  EXPECT_GE(own_rate, 0.8);
  EXPECT_LE(std::abs(colmap_rate - own_rate), 0.05 + 1e-9);
}

}  // namespace
}  // namespace semloc
