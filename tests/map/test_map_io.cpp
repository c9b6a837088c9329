// Maps in and out: `map label` (labels from detections) and COLMAP models (export, import).
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>

#include "map/synthetic_scene.h"
#include "semloc/io/colmap_model.h"
#include "semloc/map/colmap_map.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_file.h"
#include "semloc/map/map_label.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 8;

ExtractorOptions testExtractor() {
  ExtractorOptions e;
  e.name = "orb";
  e.max_features = 800;
  return e;
}

// One rendered sequence and its (labelled) map, built once for the suite.
class MapIoTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!test::haveShared()) return;
    dir_ = fs::temp_directory_path() / ("semloc_test_map_io_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    test::SyntheticScene::make().write(dir_, kFrames);
    MapBuildOptions o;
    o.extractor = testExtractor();
    o.vocabulary.depth = 3;
    SequenceSource src;
    src.dir = dir_;
    map_ = std::make_unique<SparseMap>(buildMap(loadMapSequence(src), o).map);
    saveMap(dir_ / "built.map", *map_);
  }
  static void TearDownTestSuite() {
    if (!dir_.empty()) fs::remove_all(dir_);
    map_.reset();
  }
  void SetUp() override { SEMLOC_REQUIRE_SHARED(); }

  static ColmapImportOptions importOptions() {
    ColmapImportOptions o;
    o.extractor = testExtractor();
    o.vocabulary.depth = 3;
    return o;
  }

  static fs::path dir_;
  static std::unique_ptr<SparseMap> map_;
};
fs::path MapIoTest::dir_;
std::unique_ptr<SparseMap> MapIoTest::map_;

// The map without any semantic labels (what an imported map has).
SparseMap unlabelled(const SparseMap& m) {
  SparseMap u = m;
  for (auto& f : u.frames) std::fill(f.labels.begin(), f.labels.end(), 0);
  for (auto& l : u.landmarks) {
    l.class_id = -1;
    l.vote_share = 1;
  }
  return u;
}

TEST_F(MapIoTest, LabelGivesTheBuildersLabels) {
  SparseMap m = unlabelled(*map_);
  const DetectionSet d = loadDetections(dir_ / "detections.json");
  const MapLabelStats st = labelMap(m, d, "detections.json");
  EXPECT_EQ(st.frames_with_detections, static_cast<size_t>(kFrames));
  EXPECT_GT(st.labelled_landmarks, 0u);
  EXPECT_LT(st.labelled_landmarks, st.landmarks);
  for (size_t f = 0; f < m.frames.size(); ++f)
    EXPECT_EQ(m.frames[f].labels, map_->frames[f].labels);
  for (size_t l = 0; l < m.landmarks.size(); ++l) {
    EXPECT_EQ(m.landmarks[l].class_id, map_->landmarks[l].class_id);
    EXPECT_EQ(m.landmarks[l].vote_share, map_->landmarks[l].vote_share);
  }
  // A frame missing from the detections gets no labels; a box wholly outside its image is an
  // error that leaves the map as it was.
  DetectionSet partial = d;
  partial.images.erase(map_->frames[0].name);
  SparseMap p = unlabelled(*map_);
  EXPECT_EQ(labelMap(p, partial, "partial").frames_with_detections,
            static_cast<size_t>(kFrames - 1));
  for (auto s : p.frames[0].labels) EXPECT_EQ(s, 0u);
  DetectionSet bad = d;
  bad.images[map_->frames[1].name].push_back({1, 0.9f, cv::Rect2f(5000, 5000, 10, 10)});
  SparseMap b = unlabelled(*map_);
  EXPECT_THROW(labelMap(b, bad, "bad.json"), InputError);
  EXPECT_TRUE(serializeMap(b) == serializeMap(unlabelled(*map_)));
}

void expectSameModel(const ColmapModel& a, const ColmapModel& b, double tol) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  EXPECT_EQ(a.cameras.at(1).model, b.cameras.at(1).model);
  for (size_t k = 0; k < a.cameras.at(1).params.size(); ++k)
    EXPECT_NEAR(a.cameras.at(1).params[k], b.cameras.at(1).params[k], tol);
  ASSERT_EQ(a.images.size(), b.images.size());
  for (const auto& [id, im] : a.images) {
    const auto& jm = b.images.at(id);
    EXPECT_EQ(im.name, jm.name);
    EXPECT_LE((im.q_cam_world.coeffs() - jm.q_cam_world.coeffs()).norm(), tol);
    EXPECT_LE((im.t_cam_world - jm.t_cam_world).norm(), tol);
    ASSERT_EQ(im.points.size(), jm.points.size());
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (const auto& [id, p] : a.points) {
    EXPECT_LE((p.xyz - b.points.at(id).xyz).norm(), tol);
    EXPECT_EQ(p.track.size(), b.points.at(id).track.size());
  }
}

TEST_F(MapIoTest, ColmapExportImportRoundTrip) {
  test::TempDir tmp;
  const ColmapModel model = mapToColmap(*map_);
  EXPECT_EQ(model.images.size(), map_->frames.size());
  EXPECT_EQ(model.points.size(), map_->landmarks.size());
  writeColmapText(tmp / "txt", model);
  writeColmapBinary(tmp / "bin", readColmapModel(tmp / "txt"));
  const ColmapModel back = readColmapModel(tmp / "bin");
  expectSameModel(model, back, 0);
  const ColmapImportResult r = mapFromColmap(back, dir_, importOptions());
  const SparseMap& m = r.map;
  EXPECT_EQ(cameraToJson(m.camera), cameraToJson(map_->camera));
  ASSERT_EQ(m.frames.size(), map_->frames.size());
  for (size_t f = 0; f < m.frames.size(); ++f) {
    EXPECT_EQ(m.frames[f].name, map_->frames[f].name);
    EXPECT_EQ(m.frames[f].timestamp_ns, map_->frames[f].timestamp_ns);
    EXPECT_LT((m.frames[f].T_world_cam.matrix() - map_->frames[f].T_world_cam.matrix()).norm(),
              1e-9);
  }
  // The same extractor finds the same keypoints, so nearly every landmark comes back at its
  // position with keypoints where it had them.
  EXPECT_GE(m.landmarks.size(), map_->landmarks.size() * 9 / 10);
  std::map<std::array<double, 3>, size_t> by_position;
  for (size_t i = 0; i < map_->landmarks.size(); ++i) {
    const auto& p = map_->landmarks[i].position;
    by_position[{p.x(), p.y(), p.z()}] = i;
  }
  size_t same = 0, all = 0;
  for (const auto& l : m.landmarks) {
    const auto it = by_position.find({l.position.x(), l.position.y(), l.position.z()});
    ASSERT_NE(it, by_position.end());
    std::map<int, cv::Point2f> orig;
    for (const auto& o : map_->landmarks[it->second].observations)
      orig[o.frame] = map_->frames[o.frame].keypoints[o.keypoint].pt;
    for (const auto& o : l.observations) {
      ++all;
      same += orig.count(o.frame) && orig[o.frame] == m.frames[o.frame].keypoints[o.keypoint].pt;
    }
  }
  // (ORB puts keypoints of several pyramid levels within a pixel of each other, so the nearest
  // to a reprojection is not always the one the builder matched: 85% here; SURF on the 200-frame
  // map of docs/RESULTS.md keeps 99.6% of the observations.)
  EXPECT_GE(same, all * 80 / 100) << same << " of " << all;
  EXPECT_EQ(r.stats.landmarks, m.landmarks.size());
  EXPECT_LE(r.stats.median_distance_px, 3.0);
  // Missing images are named.
  try {
    mapFromColmap(back, tmp.path(), importOptions());
    ADD_FAILURE() << "no error for missing images";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing image"), std::string::npos) << e.what();
  }
}

// Debian's COLMAP reads the exported text model and converts it text -> binary -> text.
TEST_F(MapIoTest, ColmapModelConverterReadsTheExport) {
  if (test::runCommand("command -v colmap >/dev/null 2>&1").code != 0)
    GTEST_SKIP() << "colmap not installed (apt-get install colmap); skipping model_converter check";
  test::TempDir tmp;
  const ColmapModel model = mapToColmap(*map_);
  writeColmapText(tmp / "txt", model);
  fs::create_directories(tmp / "bin");
  fs::create_directories(tmp / "txt2");
  const std::string conv = "QT_QPA_PLATFORM=offscreen colmap model_converter --input_path ";
  auto r = test::runCommand(conv + (tmp / "txt").string() + " --output_path " +
                            (tmp / "bin").string() + " --output_type BIN 2>&1");
  ASSERT_EQ(r.code, 0) << r.output;
  r = test::runCommand(conv + (tmp / "bin").string() + " --output_path " + (tmp / "txt2").string() +
                       " --output_type TXT 2>&1");
  ASSERT_EQ(r.code, 0) << r.output;
  expectSameModel(model, readColmapModel(tmp / "bin"), 1e-9);
  expectSameModel(model, readColmapModel(tmp / "txt2"), 1e-9);
}

TEST_F(MapIoTest, CliLabelExportImportLocalize) {
  test::TempDir tmp;
  const std::string built = (dir_ / "built.map").string();
  const std::string bare = (tmp / "bare.map").string(), labelled = (tmp / "labelled.map").string();
  saveMap(bare, unlabelled(*map_));
  auto r = test::runCli("map label " + bare + " --detections " +
                        (dir_ / "detections.json").string() + " -o " + labelled);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("labelled landmarks"), std::string::npos);
  EXPECT_TRUE(serializeMap(loadMap(labelled)).size() > 0);
  EXPECT_EQ(loadMap(labelled).landmarksPerClass(), map_->landmarksPerClass());
  const std::string model = (tmp / "model").string(), imported = (tmp / "imported.map").string();
  r = test::runCli("map export-colmap " + built + " " + model);
  ASSERT_EQ(r.code, 0) << r.output;
  r = test::runCli("map from-colmap " + model + " --images " + dir_.string() +
                   " --features orb --max-features 800 --detections " +
                   (dir_ / "detections.json").string() + " -o " + imported);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("landmarks with"), std::string::npos);
  EXPECT_GT(loadMap(imported).landmarksPerClass().size(), 1u);  // labelled at import
  r = test::runCli("localize --map " + imported + " --sequence " + dir_.string() +
                   " --mode semantic-fallback --out " + (tmp / "loc").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(readFile(tmp / "loc" / "summary.json"));
  EXPECT_GE(summary["summary"]["success_rate"].get<double>(), 0.75) << summary.dump();
  // Bad inputs: exit 2, the file named, nothing written.
  const std::string out = (tmp / "never.map").string();
  auto bad = [&](const std::string& args, const std::string& expect) {
    const auto b = test::runCli(args);
    EXPECT_EQ(b.code, 2) << b.output;
    EXPECT_NE(b.output.find(expect), std::string::npos) << b.output;
    EXPECT_FALSE(fs::exists(out));
  };
  bad("map from-colmap " + model + " --images " + tmp.path().string() + " -o " + out,
      "missing image");
  const std::string cams = readFile(fs::path(model) / "cameras.txt");
  writeFileAtomic(fs::path(model) / "cameras.txt",
                  "1 THIN_PRISM_FISHEYE 640 480 500 500 320 240 0 0 0 0 0 0 0 0\n");
  bad("map from-colmap " + model + " --images " + dir_.string() + " -o " + out,
      "THIN_PRISM_FISHEYE");
  writeFileAtomic(fs::path(model) / "cameras.txt", cams);
  const std::string images = readFile(fs::path(model) / "images.txt");
  writeFileAtomic(fs::path(model) / "images.txt", images.substr(0, images.size() / 2));
  bad("map from-colmap " + model + " --images " + dir_.string() + " -o " + out, "images.txt");
  bad("map label " + bare + " --detections " + (tmp / "none.json").string() + " -o " + out,
      "none.json");
}

}  // namespace
}  // namespace semloc
