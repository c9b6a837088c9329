// Issue 5's landmark-accuracy check on the project's synthetic generator (`semloc synth`): a
// small map survey is generated, a map is built from its `map_survey/` folder, and every
// landmark is compared with the generator's exact scene geometry (distanceToSurface).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "semloc/evaluation/map_accuracy.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_file.h"
#include "semloc/synth/generator.h"
#include "semloc/synth/scene.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "synth/synth_test_util.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

TEST(SynthSurface, DistanceToSurfaceIsExactForWallsAndBoxes) {
  SynthGenerator gen(test::smallSynthOptions({"td_yaw"}, 1, 2));
  const SynthWorld& w = gen.world();
  const SceneState& s = gen.session(0).state;
  // The module centre is half the smallest module extent from its walls (no object is there).
  const Eigen::Vector3d centre(w.length / 2, 0, 0);
  const double expected = std::min(w.width, w.height) / 2;
  EXPECT_NEAR(distanceToSurface(w, SceneState{}, centre), expected, 1e-12);
  EXPECT_LE(distanceToSurface(w, s, centre), expected);
  // A point on a wall, and 5 cm in front of it (away from objects: the minimum over the objects
  // can only be smaller).
  const Eigen::Vector3d on_wall = w.wallPoint(0, w.walls[0].width / 2, w.walls[0].height / 2);
  EXPECT_NEAR(distanceToSurface(w, SceneState{}, on_wall), 0, 1e-9);
  const Eigen::Vector3d inside = on_wall - 0.05 * w.walls[0].ez;
  EXPECT_NEAR(distanceToSurface(w, SceneState{}, inside), 0.05, 1e-9);
  // The front face of an object's box part.
  ASSERT_FALSE(s.objects.empty());
  const SceneObject& o = s.objects.front();
  const BoxPart& b = o.parts.front();
  const Eigen::Matrix3d R = o.pose.rotation() * b.R;
  const Eigen::Vector3d front = o.pose * b.center - R.col(2) * b.half.z();
  EXPECT_NEAR(distanceToSurface(w, s, front), 0, 1e-9);
  // 1 cm in front of it: at most 1 cm from a surface; the box centre: inside, at its smallest
  // half extent from its faces at most.
  EXPECT_LE(distanceToSurface(w, s, front - 0.01 * R.col(2)), 0.01 + 1e-9);
  EXPECT_GT(distanceToSurface(w, s, front - 0.01 * R.col(2)), 0);
  EXPECT_LE(distanceToSurface(w, s, o.pose * b.center), b.half.minCoeff() + 1e-9);
}

// The first 20 frames (4 s, about 1 m of path) of the generator's default 200-frame map survey
// (640x480 raw, `gray/` images 640x440), rendered once for the suite and written as PNGs with
// their true poses (the map survey's frames are 20 cm apart when the whole survey has 20).
constexpr int kFrames = 20;

class MapSynth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("semloc_test_map_synth_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    SynthOptions so = test::smallSynthOptions({"td_yaw"}, 1, 200);
    gen_ = std::make_unique<SynthGenerator>(so);
    seq_ = std::make_unique<MapSequence>();
    seq_->camera = gen_->grayCamera();
    for (int i = 0; i < kFrames; ++i) {
      const SynthFrame f = gen_->renderFrame(0, i);
      SequenceImage im;
      im.name = std::to_string(f.timestamp_ns) + ".png";
      im.path = dir_ / im.name;
      im.timestamp_ns = f.timestamp_ns;
      im.T_world_cam = f.T_world_cam;
      writeImageAtomic(im.path, f.gray);
      seq_->images.push_back(im);
    }
  }
  static void TearDownTestSuite() {
    if (!dir_.empty() && !std::getenv("SEMLOC_KEEP_TEST_DIRS")) fs::remove_all(dir_);
    seq_.reset();
    gen_.reset();
  }
  static MapBuildOptions options(const std::string& features) {
    MapBuildOptions o;
    o.extractor.name = features;
    o.vocabulary.depth = 3;
    return o;
  }

  static fs::path dir_;
  static std::unique_ptr<SynthGenerator> gen_;
  static std::unique_ptr<MapSequence> seq_;
};
fs::path MapSynth::dir_;
std::unique_ptr<SynthGenerator> MapSynth::gen_;
std::unique_ptr<MapSequence> MapSynth::seq_;

// Issue 5's check: median distance to the true surface < 1 cm, >= 90% within 3 cm, median
// reprojection error < 1 px after bundle adjustment, with the default extractor (SIFT).
class MapSynthFeatures : public MapSynth, public ::testing::WithParamInterface<std::string> {};

TEST_P(MapSynthFeatures, LandmarksLieOnTheGeneratorsSurface) {
  const MapBuildResult r = buildMap(*seq_, options(GetParam()));
  const SynthWorld& w = gen_->world();
  const SceneState& s = gen_->session(0).state;
  const LandmarkAccuracy a = evaluateLandmarks(
      r.map, [&](const Eigen::Vector3d& p) { return distanceToSurface(w, s, p); });
  std::cout << a.toText() << "\n" << r.stats.toText();
  ASSERT_EQ(r.map.frames.size(), static_cast<size_t>(kFrames));
  ASSERT_GT(a.landmarks, 300u);
  EXPECT_LT(a.median_distance_m, 0.01);
  EXPECT_GE(a.within_3cm, 0.90);
  EXPECT_LT(a.median_reprojection_px, 1.0);
  EXPECT_LT(r.stats.median_reprojection_px, 1.0);
}

// SURF (threshold 400) gets 88 % within 3 cm here (and 86 % on the 200-frame survey, see
// docs/RESULTS.md): below the 90 % bound, so only the default extractor is asserted.
INSTANTIATE_TEST_SUITE_P(Extractors, MapSynthFeatures, ::testing::Values("sift"));

// The map does not depend on the number of worker threads.
TEST_F(MapSynth, SameMapForAnyThreadCount) {
  MapSequence few = *seq_;
  few.images.resize(8);
  MapBuildOptions o = options("surf");
  o.threads = 1;
  const MapBuildResult r = buildMap(few, o);
  const std::string one = serializeMap(r.map);
  // SURF's Laplacian sign: no landmark joins observations of opposite signs.
  ASSERT_GT(r.map.landmarks.size(), 100u);
  for (const auto& l : r.map.landmarks) {
    const auto& first = r.map.frames[l.observations[0].frame].keypoints[l.observations[0].keypoint];
    for (const auto& ob : l.observations)
      ASSERT_EQ(r.map.frames[ob.frame].keypoints[ob.keypoint].class_id < 0, first.class_id < 0);
  }
  o.threads = 4;
  const std::string four = serializeMap(buildMap(few, o).map);
  EXPECT_GT(one.size(), 10000u);
  EXPECT_TRUE(one == four) << "1 and 4 threads give different maps";
  o.threads = -1;
  EXPECT_THROW(o.Check(), OptionError);
}

}  // namespace
}  // namespace semloc
