// `map from-colmap --database`: a COLMAP model and a COLMAP database (COLMAP's schema, written by
// the test with the SQLite C API) of an exact synthetic scene: the map takes the database's
// keypoints and SIFT descriptors and the model's tracks. Bad databases: one InputError naming
// the file, CLI exit 2, nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "semloc/io/colmap_database.h"
#include "semloc/io/colmap_model.h"
#include "semloc/map/colmap_db_map.h"
#include "semloc/map/colmap_map.h"
#include "semloc/util/error.h"
#include "support/cli.h"
#include "support/colmap_db_writer.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

constexpr int kPoints = 30, kExtra = 5, kImages = 3;

struct DbScene {
  ColmapModel model;
  std::vector<cv::Mat> sift;  // per image: OpenCV-convention descriptors (CV_32F)

  DbScene() {
    ColmapCamera cam;
    cam.id = 1;
    cam.model = "PINHOLE";
    cam.width = 640;
    cam.height = 480;
    cam.params = {500, 500, 320, 240};
    model.cameras[1] = cam;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1), uz(4, 8), upx(20, 600);
    std::uniform_int_distribution<int> ud(0, 60);
    for (int p = 1; p <= kPoints; ++p) {
      ColmapPoint3D pt;
      pt.id = static_cast<uint64_t>(p);
      pt.xyz = {u(rng), u(rng), uz(rng)};
      model.points[pt.id] = pt;
    }
    for (int i = 1; i <= kImages; ++i) {
      ColmapImage im;
      im.id = static_cast<uint32_t>(i);
      im.camera_id = 1;
      im.name = "gray/" + std::to_string(100 * i) + ".png";
      im.t_cam_world = {-0.3 * (i - 1), 0, 0};
      for (auto& [id, pt] : model.points) {
        const Eigen::Vector3d pc = pt.xyz + im.t_cam_world;
        im.points.push_back(
            {500 * pc.x() / pc.z() + 320, 500 * pc.y() / pc.z() + 240, static_cast<int64_t>(id)});
        pt.track.push_back({im.id, static_cast<uint32_t>(im.points.size() - 1)});
      }
      for (int e = 0; e < kExtra; ++e) im.points.push_back({upx(rng), upx(rng) * 0.7, -1});
      cv::Mat d(static_cast<int>(im.points.size()), 128, CV_32F);
      for (int r = 0; r < d.rows; ++r) {
        double n = 0;
        for (int c = 0; c < 128; ++c) n += std::pow(d.at<float>(r, c) = float(ud(rng)), 2);
        for (int c = 0; c < 128; ++c)
          d.at<float>(r, c) =
              std::min(255.0f, std::round(float(512 * d.at<float>(r, c) / std::sqrt(n))));
      }
      sift.push_back(d);
      model.images[im.id] = im;
    }
  }

  // The database: every image (or all but `skip`), keypoints N x 4, RootSIFT descriptors.
  void writeDatabase(const fs::path& path, int skip = 0, int descriptor_cols = 128) const {
    test::ColmapDbWriter w(path);
    w.camera(1, 1, 640, 480, {500, 500, 320, 240});
    for (const auto& [id, im] : model.images) {
      if (static_cast<int>(id) == skip) continue;
      w.image(static_cast<int>(id), im.name, 1);
      cv::Mat kp(static_cast<int>(im.points.size()), 4, CV_32F);
      for (int r = 0; r < kp.rows; ++r) {
        kp.at<float>(r, 0) = static_cast<float>(im.points[r].x);
        kp.at<float>(r, 1) = static_cast<float>(im.points[r].y);
        kp.at<float>(r, 2) = 2.0f;
        kp.at<float>(r, 3) = 0.3f;
      }
      const cv::Mat d = test::colmapRootSift(sift[id - 1]);
      w.features(static_cast<int>(id), kp, d.colRange(0, descriptor_cols).clone());
    }
  }
};

#define SEMLOC_REQUIRE_SQLITE() \
  if (!colmapDatabaseSupport()) \
  GTEST_SKIP() << "built without SQLite (scripts/dev installs libsqlite3-dev)"

TEST(ColmapDatabase, MapTakesTheDatabasesKeypointsDescriptorsAndTracks) {
  SEMLOC_REQUIRE_SQLITE();
  test::TempDir tmp;
  const DbScene scene;
  scene.writeDatabase(tmp / "database.db");
  const auto r = mapFromColmapDatabase(scene.model, tmp / "database.db", {});
  const SparseMap& map = r.map;
  EXPECT_EQ(map.extractor.name, "sift");
  ASSERT_EQ(map.frames.size(), static_cast<size_t>(kImages));
  EXPECT_EQ(r.stats.landmarks, static_cast<size_t>(kPoints));
  EXPECT_EQ(r.stats.observations, static_cast<size_t>(kPoints * kImages));
  float worst_desc = 0;
  for (size_t f = 0; f < map.frames.size(); ++f) {
    const ColmapImage& im = scene.model.images.at(static_cast<uint32_t>(f + 1));
    ASSERT_EQ(map.frames[f].size(), static_cast<size_t>(kPoints + kExtra));
    EXPECT_EQ(map.frames[f].name, im.name);
    EXPECT_EQ(map.frames[f].timestamp_ns, static_cast<int64_t>(100 * (f + 1)));
    for (size_t k = 0; k < im.points.size(); ++k) {
      EXPECT_NEAR(map.frames[f].keypoints[k].pt.x, im.points[k].x - 0.5, 1e-4);
      EXPECT_NEAR(map.frames[f].keypoints[k].pt.y, im.points[k].y - 0.5, 1e-4);
    }
    cv::Mat diff;
    cv::absdiff(map.frames[f].descriptors, scene.sift[f], diff);
    double mx = 0;
    cv::minMaxLoc(diff, nullptr, &mx);
    worst_desc = std::max(worst_desc, static_cast<float>(mx));
  }
  // RootSIFT quantised to uint8 and back: within a few units of OpenCV's 0..255 values.
  EXPECT_LE(worst_desc, 4.0f);
  // Each landmark reprojects onto its observations' keypoints (camera and keypoints shifted
  // alike from COLMAP's convention).
  double worst_px = 0;
  for (const auto& l : map.landmarks)
    for (const auto& o : l.observations) {
      const MapFrame& f = map.frames[o.frame];
      const Eigen::Vector2d px = map.camera.project(f.T_world_cam.inverse() * l.position);
      const auto& kp = f.keypoints[o.keypoint].pt;
      worst_px = std::max(worst_px, std::hypot(px.x() - kp.x, px.y() - kp.y));
    }
  EXPECT_LT(worst_px, 1e-3);
}

// export-colmap --database and back: the same keypoints, descriptors (to the uint8 rounding),
// landmarks and observations; the matches written are the tracks' pairs.
TEST(ColmapDatabase, ExportedDatabaseReadsBack) {
  SEMLOC_REQUIRE_SQLITE();
  test::TempDir tmp;
  const DbScene scene;
  scene.writeDatabase(tmp / "database.db");
  const SparseMap a = mapFromColmapDatabase(scene.model, tmp / "database.db", {}).map;
  const ColmapModel model = mapToColmap(a);
  const size_t pairs =
      writeMapColmapDatabase(a, model, tmp / "out.db", ColmapSiftNormalization::kL1Root);
  EXPECT_EQ(pairs, 3u);  // every two of the three images share the points
  EXPECT_FALSE(fs::exists(tmp / "out.db.partial"));
  const SparseMap b = mapFromColmapDatabase(model, tmp / "out.db", {}).map;
  ASSERT_EQ(b.frames.size(), a.frames.size());
  for (size_t f = 0; f < a.frames.size(); ++f) {
    ASSERT_EQ(b.frames[f].size(), a.frames[f].size());
    for (size_t k = 0; k < a.frames[f].size(); ++k)
      EXPECT_NEAR(b.frames[f].keypoints[k].pt.x, a.frames[f].keypoints[k].pt.x, 1e-4);
    cv::Mat diff;
    cv::absdiff(b.frames[f].descriptors, a.frames[f].descriptors, diff);
    double mx = 0;
    cv::minMaxLoc(diff, nullptr, &mx);
    EXPECT_LE(mx, 3.0);
  }
  ASSERT_EQ(b.landmarks.size(), a.landmarks.size());
  for (size_t l = 0; l < a.landmarks.size(); ++l)
    EXPECT_EQ(b.landmarks[l].observations, a.landmarks[l].observations);
}

TEST(ColmapDatabase, BadDatabasesAndCommandLine) {
  SEMLOC_REQUIRE_SQLITE();
  test::TempDir tmp;
  const DbScene scene;
  writeColmapText(tmp / "model", scene.model);
  scene.writeDatabase(tmp / "good.db");
  const auto ok =
      test::runCli("map from-colmap '" + (tmp / "model").string() + "' --database '" +
                   (tmp / "good.db").string() + "' -o '" + (tmp / "m.map").string() + "'");
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("30 landmarks with 90 observations"), std::string::npos) << ok.output;
  EXPECT_TRUE(fs::exists(tmp / "m.map"));

  auto expectBad = [&](const fs::path& db, const std::string& part) {
    try {
      mapFromColmapDatabase(scene.model, db, {});
      ADD_FAILURE() << db << ": no InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(db.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    const fs::path out = tmp / "bad.map";
    const auto r = test::runCli("map from-colmap '" + (tmp / "model").string() + "' --database '" +
                                db.string() + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_FALSE(fs::exists(out));
  };
  scene.writeDatabase(tmp / "noimage.db", 3);
  expectBad(tmp / "noimage.db", "no image 'gray/300.png'");
  scene.writeDatabase(tmp / "desc64.db", 0, 64);
  expectBad(tmp / "desc64.db", "64-d");
  {
    scene.writeDatabase(tmp / "fewer.db");
    test::ColmapDbWriter(tmp / "fewer.db", false)
        .sql("UPDATE keypoints SET rows = 3 WHERE image_id = 2");
  }
  expectBad(tmp / "fewer.db", "blob of");
  { std::ofstream(tmp / "junk.db") << "definitely not sqlite\n"; }
  expectBad(tmp / "junk.db", "not a COLMAP database");
  expectBad(tmp / "missing.db", "no such file");
  fs::copy_file(tmp / "good.db", tmp / "cut.db");
  fs::resize_file(tmp / "cut.db", fs::file_size(tmp / "good.db") / 3);
  expectBad(tmp / "cut.db", "");
}

}  // namespace
}  // namespace semloc
