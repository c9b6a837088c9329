#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <memory>
#include <thread>

#include "map/synthetic_scene.h"
#include "semloc/features/extractor.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_file.h"
#include "semloc/map/map_ops.h"
#include "semloc/map/sparse_map.h"
#include "semloc/semantic/labels.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

constexpr int kFrames = 10;

// One rendered sequence and its map, built once for the suite.
class MapBuildTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!test::haveShared()) return;
    dir_ = fs::temp_directory_path() / ("semloc_test_map_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    scene_ = std::make_unique<test::SyntheticScene>(test::SyntheticScene::make());
    scene_->write(dir_, kFrames);
    MapBuildOptions o;
    o.extractor.name = "sift";
    o.extractor.max_features = 1200;
    o.vocabulary.depth = 3;
    SequenceSource src;
    src.dir = dir_;
    result_ = std::make_unique<MapBuildResult>(buildMap(loadMapSequence(src), o));
  }
  static void TearDownTestSuite() {
    if (!dir_.empty()) fs::remove_all(dir_);
    result_.reset();
    scene_.reset();
  }
  void SetUp() override { SEMLOC_REQUIRE_SHARED(); }

  static fs::path dir_;
  static std::unique_ptr<test::SyntheticScene> scene_;
  static std::unique_ptr<MapBuildResult> result_;
};
fs::path MapBuildTest::dir_;
std::unique_ptr<test::SyntheticScene> MapBuildTest::scene_;
std::unique_ptr<MapBuildResult> MapBuildTest::result_;

TEST_F(MapBuildTest, LandmarksLieOnTheTrueSurface) {
  const SparseMap& map = result_->map;
  ASSERT_EQ(map.frames.size(), static_cast<size_t>(kFrames));
  ASSERT_GT(map.landmarks.size(), 500u);
  std::vector<double> d;
  for (const auto& l : map.landmarks) d.push_back(scene_->distanceToSurface(l.position));
  const double within3 =
      static_cast<double>(std::count_if(d.begin(), d.end(), [](double x) { return x < 0.03; })) /
      d.size();
  std::cout << "landmarks " << map.landmarks.size() << ", median distance to surface "
            << median(d) * 100 << " cm, within 3 cm " << within3 * 100 << "%, median reprojection "
            << result_->stats.median_reprojection_px << " px\n"
            << result_->stats.toText();
  EXPECT_LT(median(d), 0.01);
  EXPECT_GE(within3, 0.90);
  EXPECT_LT(result_->stats.median_reprojection_px, 1.0);
  EXPECT_GT(result_->stats.retrieval_pairs, 0);
}

TEST_F(MapBuildTest, LinksAreConsistent) {
  const SparseMap& map = result_->map;
  EXPECT_NO_THROW(map.validate("test"));
  for (size_t li = 0; li < map.landmarks.size(); ++li) {
    const auto& l = map.landmarks[li];
    ASSERT_GE(l.observations.size(), 2u);
    std::vector<int> frames;
    for (const auto& o : l.observations) {
      EXPECT_EQ(map.frames[o.frame].landmark[o.keypoint], static_cast<int>(li));
      frames.push_back(o.frame);
    }
    std::sort(frames.begin(), frames.end());
    EXPECT_EQ(std::adjacent_find(frames.begin(), frames.end()), frames.end())
        << "two observations in one image";
  }
}

TEST_F(MapBuildTest, LandmarksTakeTheMajorityClass) {
  const SparseMap& map = result_->map;
  int vent = 0, vent_ok = 0, bag = 0, bag_ok = 0, none = 0, none_ok = 0;
  for (const auto& l : map.landmarks) {
    const int c = test::SyntheticScene::trueClass(l.position, 0.05);
    if (c == 1) {
      ++vent;
      vent_ok += l.class_id == 1;
    } else if (c == 6) {
      ++bag;
      bag_ok += l.class_id == 6;
    } else if (test::SyntheticScene::outsideBoxes(l.position, 0.1)) {
      ++none;
      none_ok += l.class_id == -1;
    }
    EXPECT_GT(l.vote_share, 0.0f);
    EXPECT_LE(l.vote_share, 1.0f);
  }
  ASSERT_GT(vent, 20);
  ASSERT_GT(bag, 20);
  ASSERT_GT(none, 20);
  EXPECT_GE(vent_ok, 0.9 * vent);
  EXPECT_GE(bag_ok, 0.9 * bag);
  EXPECT_GE(none_ok, 0.9 * none);
}

TEST_F(MapBuildTest, KeepStaticKeepsOnlyStaticLandmarksAndIsSmaller) {
  const SparseMap& full = result_->map;
  const SparseMap st = pruneMap(full, full.classes.staticMask(), "static");
  ASSERT_GT(st.landmarks.size(), 0u);
  EXPECT_LT(st.landmarks.size(), full.landmarks.size());
  for (const auto& l : st.landmarks) {
    ASSERT_GE(l.class_id, 0);
    EXPECT_TRUE(full.classes.findById(l.class_id)->is_static);
  }
  for (const auto& f : st.frames)
    for (auto s : f.labels) EXPECT_NE(s & full.classes.staticMask(), 0u);
  EXPECT_EQ(st.database.size(), st.frames.size());
  EXPECT_LT(mapSectionBytes(st).total, mapSectionBytes(full).total / 2);
  EXPECT_LT(st.memoryBytes(), full.memoryBytes() / 2);
  // Round trip of the pruned map too.
  const SparseMap back = parseMap(serializeMap(st), "pruned");
  EXPECT_TRUE(serializeMap(back) == serializeMap(st));
}

TEST_F(MapBuildTest, SaveLoadRoundTripIsExact) {
  test::TempDir tmp;
  const SparseMap& map = result_->map;
  saveMap(tmp / "map.semloc", map);
  const SparseMap back = loadMap(tmp / "map.semloc");
  EXPECT_TRUE(serializeMap(back) == serializeMap(map));
  ASSERT_EQ(back.frames.size(), map.frames.size());
  for (size_t i = 0; i < map.frames.size(); ++i) {
    const auto& a = map.frames[i];
    const auto& b = back.frames[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.timestamp_ns, b.timestamp_ns);
    EXPECT_EQ(a.T_world_cam.matrix(), b.T_world_cam.matrix());
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.labels, b.labels);
    EXPECT_EQ(a.landmark, b.landmark);
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
    for (size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a.keypoints[k].pt, b.keypoints[k].pt);
      EXPECT_EQ(a.keypoints[k].octave, b.keypoints[k].octave);
    }
  }
  ASSERT_EQ(back.landmarks.size(), map.landmarks.size());
  for (size_t i = 0; i < map.landmarks.size(); ++i) {
    EXPECT_EQ(back.landmarks[i].position, map.landmarks[i].position);
    EXPECT_EQ(back.landmarks[i].class_id, map.landmarks[i].class_id);
    EXPECT_EQ(back.landmarks[i].vote_share, map.landmarks[i].vote_share);
    EXPECT_EQ(back.landmarks[i].observations, map.landmarks[i].observations);
  }
  EXPECT_TRUE(back.vocabulary == map.vocabulary);
  EXPECT_EQ(back.database.vectors(), map.database.vectors());
  EXPECT_EQ(back.extractor.toJson(), map.extractor.toJson());
  EXPECT_EQ(cameraToJson(back.camera), cameraToJson(map.camera));
}

// Loading only the keypoints with landmarks keeps exactly those (in order, with their
// descriptors, labels and landmarks), renumbers the observations onto them, and leaves the
// retrieval database as it was.
TEST_F(MapBuildTest, LandmarkKeypointsOnlyKeepsWhatLocalizationReads) {
  test::TempDir tmp;
  const SparseMap& map = result_->map;
  saveMap(tmp / "map.semloc", map);
  MapLoadOptions lo;
  lo.landmark_keypoints_only = true;
  const SparseMap small = loadMap(tmp / "map.semloc", lo);
  ASSERT_EQ(small.frames.size(), map.frames.size());
  size_t kept = 0, all = 0;
  for (size_t i = 0; i < map.frames.size(); ++i) {
    const MapFrame& a = map.frames[i];
    const MapFrame& b = small.frames[i];
    std::vector<int> expected;
    for (size_t k = 0; k < a.size(); ++k)
      if (a.landmark[k] >= 0) expected.push_back(static_cast<int>(k));
    ASSERT_EQ(b.size(), expected.size()) << "frame " << i;
    for (size_t j = 0; j < expected.size(); ++j) {
      const int k = expected[j];
      EXPECT_EQ(b.keypoints[j].pt, a.keypoints[k].pt);
      EXPECT_EQ(b.labels[j], a.labels[k]);
      EXPECT_EQ(b.landmark[j], a.landmark[k]);
      EXPECT_EQ(
          cv::norm(b.descriptors.row(static_cast<int>(j)), a.descriptors.row(k), cv::NORM_INF),
          0.0);
    }
    kept += b.size();
    all += a.size();
  }
  EXPECT_LT(kept, all);
  ASSERT_EQ(small.landmarks.size(), map.landmarks.size());
  for (size_t l = 0; l < map.landmarks.size(); ++l) {
    ASSERT_EQ(small.landmarks[l].observations.size(), map.landmarks[l].observations.size());
    for (size_t o = 0; o < map.landmarks[l].observations.size(); ++o) {
      const Observation& was = map.landmarks[l].observations[o];
      const Observation& now = small.landmarks[l].observations[o];
      EXPECT_EQ(now.frame, was.frame);
      EXPECT_EQ(small.frames[now.frame].keypoints[now.keypoint].pt,
                map.frames[was.frame].keypoints[was.keypoint].pt);
    }
  }
  EXPECT_EQ(small.database.vectors(), map.database.vectors());
  // Localizing against it gives the same results: Localization.LandmarkKeypointsOnlyMapGives...
}

// A string field with invalid UTF-8 (proto3 refuses it) is an InputError naming the file, and
// the library prints nothing: libprotobuf's own complaint to stderr is silenced.
TEST_F(MapBuildTest, InvalidUtf8IsAnErrorAndNothingIsPrinted) {
  SparseMap map = result_->map;
  map.keep = "all\xff";  // serialized as it is (libprotobuf complains while writing, not here)
  const std::string bytes = serializeMap(map);
  ::testing::internal::CaptureStderr();
  try {
    parseMap(bytes, "utf8.map");
    ADD_FAILURE() << "invalid UTF-8 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("utf8.map"), std::string::npos) << e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_F(MapBuildTest, CorruptFilesFailCleanly) {
  const std::string bytes = serializeMap(result_->map);
  // Truncated.
  for (size_t len :
       {size_t{0}, size_t{5}, size_t{20}, bytes.size() / 3, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_THROW(parseMap(bytes.substr(0, len), "truncated.map"), InputError) << len;
  }
  // Bit flips all over the file.
  for (int i = 0; i < 120; ++i) {
    std::string b = bytes;
    const size_t pos = (static_cast<size_t>(i) * 7919u * 104729u + 13u) % b.size();
    b[pos] = static_cast<char>(b[pos] ^ (1 << (i % 8)));
    try {
      parseMap(b, "flipped.map");
      ADD_FAILURE() << "bit flip at " << pos << " was not detected";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("flipped.map"), std::string::npos);
    }
  }
  // Wrong version: the envelope's version varint follows the magic ("\x0a\x0asemloc-map\x10").
  std::string v = bytes;
  ASSERT_EQ(v.substr(0, 13), std::string("\x0a\x0asemloc-map\x10", 13));
  ASSERT_EQ(v[13], '\x01');  // ISS classes (ids < 64): version 1, the narrow-label layout
  v[13] = '\x03';            // versions 1 and 2 are read; 3 is not
  try {
    parseMap(v, "v3.map");
    ADD_FAILURE() << "wrong version accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 3"), std::string::npos) << e.what();
  }
  // Not a map at all, and a missing file.
  EXPECT_THROW(parseMap("hello world, not a map", "text.map"), InputError);
  EXPECT_THROW(loadMap("/nonexistent/semloc.map"), InputError);
}

TEST_F(MapBuildTest, RetrievalFindsTheNearestKeyframe) {
  const SparseMap& map = result_->map;
  ExtractorOptions eo = map.extractor;
  const auto extractor = createExtractor(eo);
  int hits = 0, total = 0;
  for (int i = 0; i + 1 < kFrames; ++i) {
    // A held-out frame between keyframes i and i+1, a third of the way.
    const double u = (i + 0.33) / (kFrames - 1);
    const Rigid3 T = test::SyntheticScene::pose(u);
    const Features f = extractor->extract(scene_->render(T));
    const auto top = map.queryFrames(f.descriptors, 5);
    int nearest = 0;
    double best = 1e9;
    for (size_t k = 0; k < map.frames.size(); ++k) {
      const double d = (map.frames[k].T_world_cam.translation() - T.translation()).norm();
      if (d < best) {
        best = d;
        nearest = static_cast<int>(k);
      }
    }
    ++total;
    hits += std::any_of(top.begin(), top.end(),
                        [&](const RetrievalResult& r) { return r.frame == nearest; });
  }
  std::cout << "retrieval: nearest keyframe in top 5 for " << hits << "/" << total
            << " held-out frames\n";
  EXPECT_GE(hits, 0.9 * total);
}

TEST_F(MapBuildTest, CliBuildInfoPrune) {
  test::TempDir tmp;
  const std::string cli = SEMLOC_CLI;
  const std::string map = (tmp / "m.semloc").string(), st = (tmp / "s.semloc").string();
  const std::string out = (tmp / "out.txt").string();
  auto run = [&](const std::string& args) {
    return std::system((cli + " " + args + " > " + out + " 2>&1").c_str());
  };
  auto text = [&] {
    std::ifstream f(out);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  ASSERT_EQ(run("map build " + dir_.string() + " -o " + map +
                " --features orb --max-features 800 --depth 3"),
            0)
      << text();
  EXPECT_NE(text().find("timings"), std::string::npos);
  EXPECT_TRUE(fs::exists(map + ".log.json"));
  ASSERT_EQ(run("map info " + map), 0) << text();
  EXPECT_NE(text().find("landmarks"), std::string::npos);
  EXPECT_NE(text().find("descriptors"), std::string::npos);
  ASSERT_EQ(run("map prune " + map + " --keep static -o " + st), 0) << text();
  ASSERT_EQ(run("map info " + st), 0) << text();
  EXPECT_NE(text().find("static"), std::string::npos);
  ASSERT_EQ(run("map info --json " + st), 0) << text();
  EXPECT_NE(text().find("\"landmarks_per_class\""), std::string::npos);
  // The same build again gives the same bytes. --keep static at build time is the paper's map:
  // features detected only inside static-class boxes, so every keypoint is labelled static.
  const std::string map2 = (tmp / "m2.semloc").string(), st2 = (tmp / "s2.semloc").string();
  ASSERT_EQ(run("map build " + dir_.string() + " -o " + map2 +
                " --features orb --max-features 800 --depth 3"),
            0);
  EXPECT_TRUE(readFile(map) == readFile(map2));
  ASSERT_EQ(run("map build " + dir_.string() + " -o " + st2 +
                " --features orb --max-features 800 --depth 3 --keep static"),
            0);
  {
    const SparseMap built = loadMap(st2);
    EXPECT_EQ(built.build["options"]["keep"], "static");
    EXPECT_GT(built.landmarks.size(), 0u);
    size_t keypoints = 0;
    for (const auto& f : built.frames) {
      keypoints += f.size();
      for (auto l : f.labels) EXPECT_NE(l & built.classes.staticMask(), 0u);
    }
    EXPECT_GT(keypoints, 0u);
    for (const auto& l : built.landmarks)
      EXPECT_TRUE(built.classes.findById(l.class_id)->is_static);
  }
  // Pose noise: seeded, and it changes the map.
  const std::string n1 = (tmp / "n1.semloc").string();
  ASSERT_EQ(run("map build " + dir_.string() + " -o " + n1 +
                " --features orb --max-features 800 --depth 3 --pose-noise 2,0.5 --seed 7"),
            0)
      << text();
  EXPECT_FALSE(readFile(n1) == readFile(map));
  // A vocabulary trained on one map serves another build.
  const std::string voc = (tmp / "orb.vocab").string(), mv = (tmp / "mv.semloc").string();
  ASSERT_EQ(run("vocab train " + map + " -o " + voc + " --depth 2"), 0) << text();
  ASSERT_EQ(run("map build " + dir_.string() + " -o " + mv +
                " --features orb --max-features 800 --vocabulary " + voc),
            0)
      << text();
  EXPECT_EQ(loadMap(mv).vocabulary, loadVocabulary(voc));
  // A float vocabulary does not fit binary descriptors.
  EXPECT_NE(run("map build " + dir_.string() + " -o " + mv +
                " --features sift --max-features 100 --vocabulary " + voc + " --temporal 1"),
            0);
  // Errors: exit code 2 with the file named.
  std::ofstream(tmp / "bad.semloc") << "garbage";
  EXPECT_NE(run("map info " + (tmp / "bad.semloc").string()), 0);
  EXPECT_NE(text().find("bad.semloc"), std::string::npos);
  EXPECT_NE(run("map build " + dir_.string() + " -o " + map + " --pose-noise 2"), 0);
}

}  // namespace
}  // namespace semloc

namespace semloc {
namespace {

// Not part of the suite: writes the rendered sequence for the figures in docs/RESULTS.md.
//   SEMLOC_SYNTHETIC_OUT=/tmp/synth SEMLOC_SYNTHETIC_FRAMES=20
//     build/tests/semloc_tests --gtest_also_run_disabled_tests
//     --gtest_filter='*DISABLED_WriteSyntheticSequence'
TEST(MapSyntheticSequence, DISABLED_WriteSyntheticSequence) {
  SEMLOC_REQUIRE_SHARED();
  const char* out = std::getenv("SEMLOC_SYNTHETIC_OUT");
  ASSERT_NE(out, nullptr) << "set SEMLOC_SYNTHETIC_OUT";
  const char* n = std::getenv("SEMLOC_SYNTHETIC_FRAMES");
  test::SyntheticScene::make().write(out, n ? std::atoi(n) : 20);
}

}  // namespace
}  // namespace semloc

namespace semloc {
namespace {

// Not part of the suite: landmark accuracy of a map built on the written sequence.
//   SEMLOC_SYNTHETIC_MAP=map.semloc build/tests/semloc_tests --gtest_also_run_disabled_tests
//     --gtest_filter='*DISABLED_EvaluateSyntheticMap'
TEST(MapSyntheticSequence, DISABLED_EvaluateSyntheticMap) {
  SEMLOC_REQUIRE_SHARED();
  const char* path = std::getenv("SEMLOC_SYNTHETIC_MAP");
  ASSERT_NE(path, nullptr) << "set SEMLOC_SYNTHETIC_MAP";
  const SparseMap map = loadMap(path);
  const auto scene = test::SyntheticScene::make();
  std::vector<double> d, reproj;
  for (const auto& l : map.landmarks) {
    d.push_back(scene.distanceToSurface(l.position));
    reproj.push_back(l.reprojection_error);
  }
  const double within3 =
      static_cast<double>(std::count_if(d.begin(), d.end(), [](double x) { return x < 0.03; })) /
      d.size();
  std::sort(d.begin(), d.end());
  std::cout << "landmarks " << map.landmarks.size() << ": distance to the true surface median "
            << median(d) * 100 << " cm, p90 " << d[d.size() * 9 / 10] * 100 << " cm, within 3 cm "
            << within3 * 100 << "%; median of per-landmark mean reprojection error "
            << median(reproj) << " px\n";
  // Retrieval for held-out frames a third and two thirds of the way between keyframes.
  const auto extractor = createExtractor(map.extractor);
  const int n = static_cast<int>(map.frames.size());
  int top1 = 0, top5 = 0, total = 0;
  double query_ms = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (double off : {0.33, 0.67}) {
      const Rigid3 T = test::SyntheticScene::pose((i + off) / (n - 1));
      const Features f = extractor->extract(scene.render(T));
      // A static map is queried with the query's static keypoints, as a relocalizer does.
      cv::Mat q = f.descriptors;
      if (map.keep == "static") {
        const auto labels = labelKeypoints(f.keypoints, scene.detections(T));
        std::vector<cv::Mat> rows;
        for (size_t k = 0; k < labels.size(); ++k)
          if (labels[k] & map.classes.staticMask())
            rows.push_back(f.descriptors.row(static_cast<int>(k)));
        if (!rows.empty()) cv::vconcat(rows, q);
      }
      const auto t0 = std::chrono::steady_clock::now();
      const auto top = map.queryFrames(q, 5);
      query_ms +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      int nearest = 0;
      double best = 1e9;
      for (int k = 0; k < n; ++k) {
        const double dist = (map.frames[k].T_world_cam.translation() - T.translation()).norm();
        if (dist < best) {
          best = dist;
          nearest = k;
        }
      }
      ++total;
      top1 += !top.empty() && top[0].frame == nearest;
      top5 += std::any_of(top.begin(), top.end(),
                          [&](const RetrievalResult& r) { return r.frame == nearest; });
    }
  std::cout << "retrieval of " << total << " held-out frames: nearest keyframe first " << top1
            << ", in top 5 " << top5 << "; mean query (transform + index) " << query_ms / total
            << " ms\n";
}

}  // namespace
}  // namespace semloc

namespace semloc {
namespace {

TEST_F(MapBuildTest, ConcurrentQueriesAgree) {
  const SparseMap& map = result_->map;
  std::vector<std::vector<RetrievalResult>> expected;
  for (const auto& f : map.frames) expected.push_back(map.queryFrames(f.descriptors, 5));
  std::vector<std::thread> threads;
  std::atomic<int> mismatches{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (size_t i = 0; i < map.frames.size(); ++i) {
        const auto r = map.queryFrames(map.frames[i].descriptors, 5);
        if (r.size() != expected[i].size() || r.at(0).frame != expected[i].at(0).frame)
          ++mismatches;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches.load(), 0);
  for (size_t i = 0; i < map.frames.size(); ++i)
    EXPECT_EQ(expected[i].at(0).frame, static_cast<int>(i));
}

TEST_F(MapBuildTest, ExtractorSettingsMustMatchTheMap) {
  const SparseMap& map = result_->map;
  EXPECT_NO_THROW(requireMapExtractor(map, map.extractor));
  ExtractorOptions other = map.extractor;
  other.max_features = 10;
  EXPECT_THROW(requireMapExtractor(map, other), OptionError);
  EXPECT_NO_THROW(requireMapExtractor(map, other, true));
}

TEST_F(MapBuildTest, AnyImagesWithPosesAndCamera) {
  test::TempDir tmp;
  // A plain folder of images, a "name pose" file and a camera JSON.
  fs::create_directories(tmp / "images");
  std::ofstream poses(tmp / "poses.txt");
  poses << std::setprecision(17);
  SequenceSource ds;
  ds.dir = dir_;
  const MapSequence ref = loadMapSequence(ds);
  for (const auto& im : ref.images) {
    const std::string name = fs::path(im.name).filename().string();
    fs::copy_file(im.path, tmp / "images" / name);
    const Eigen::Quaterniond q(im.T_world_cam.linear());
    const auto& t = im.T_world_cam.translation();
    poses << name << " " << t.x() << " " << t.y() << " " << t.z() << " " << q.x() << " " << q.y()
          << " " << q.z() << " " << q.w() << "\n";
  }
  poses.close();
  saveCamera(tmp / "camera.json", ref.camera);
  SequenceSource src;
  src.dir = tmp.path();
  src.images = tmp / "images";
  src.poses = tmp / "poses.txt";
  src.camera = tmp / "camera.json";
  const MapSequence seq = loadMapSequence(src);
  ASSERT_EQ(seq.images.size(), ref.images.size());
  EXPECT_FALSE(seq.detections.has_value());
  for (size_t i = 0; i < seq.images.size(); ++i)
    EXPECT_TRUE(seq.images[i].T_world_cam.isApprox(ref.images[i].T_world_cam, 1e-12));
  MapBuildOptions o;
  o.extractor.name = "orb";
  o.extractor.max_features = 500;
  o.vocabulary.depth = 2;
  const auto r = buildMap(seq, o);
  EXPECT_GT(r.map.landmarks.size(), 100u);
  for (const auto& l : r.map.landmarks) EXPECT_EQ(l.class_id, -1);  // no detections
  o.keep = "static";
  EXPECT_THROW(buildMap(seq, o), InputError);
  // A missing pose is an error naming the file and the image.
  std::ofstream(tmp / "few.txt") << "nothing.png 0 0 0 0 0 0 1\n";
  src.poses = tmp / "few.txt";
  try {
    loadMapSequence(src);
    ADD_FAILURE() << "missing poses accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("few.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semloc

namespace semloc {
namespace {

TEST_F(MapBuildTest, KeyframesByBaseline) {
  SequenceSource src;
  src.dir = dir_;
  const MapSequence seq = loadMapSequence(src);
  MapBuildOptions o;
  o.extractor.name = "orb";
  o.extractor.max_features = 300;
  o.vocabulary.depth = 2;
  o.keyframe_min_baseline_m = 0.25;  // rotation threshold unused (0)
  const auto r = buildMap(seq, o);
  EXPECT_LT(r.map.frames.size(), seq.images.size());
  EXPECT_GE(r.map.frames.size(), 3u);
  for (size_t i = 1; i < r.map.frames.size(); ++i)
    EXPECT_GE(
        (r.map.frames[i].T_world_cam.translation() - r.map.frames[i - 1].T_world_cam.translation())
            .norm(),
        0.25);
  MapBuildOptions bad = o;
  bad.keep = "some";
  EXPECT_THROW(buildMap(seq, bad), OptionError);
}

}  // namespace
}  // namespace semloc

namespace semloc {
namespace {

TEST_F(MapBuildTest, PoseNoiseIsSeeded) {
  SequenceSource src;
  src.dir = dir_;
  const MapSequence seq = loadMapSequence(src);
  MapBuildOptions o;
  o.extractor.name = "orb";
  o.extractor.max_features = 300;
  o.vocabulary.depth = 2;
  o.pose_noise_cm = 2;
  o.pose_noise_deg = 0.5;
  o.seed = 7;
  const auto a = buildMap(seq, o), b = buildMap(seq, o);
  EXPECT_TRUE(serializeMap(a.map) == serializeMap(b.map));
  o.seed = 8;
  const auto c = buildMap(seq, o);
  EXPECT_FALSE(serializeMap(a.map) == serializeMap(c.map));
  double sum_t = 0, sum_r = 0;
  for (size_t i = 0; i < seq.images.size(); ++i) {
    const Rigid3& T = a.map.frames[i].T_world_cam;
    sum_t += (T.translation() - seq.images[i].T_world_cam.translation()).norm();
    sum_r += rotationErrorDeg(T.linear(), seq.images[i].T_world_cam.linear());
  }
  // Per-axis sigma 2 cm / 0.5 deg: mean norm about 3.2 cm / 0.8 deg.
  EXPECT_NEAR(sum_t / seq.images.size(), 0.032, 0.02);
  EXPECT_NEAR(sum_r / seq.images.size(), 0.8, 0.5);
}

}  // namespace
}  // namespace semloc
