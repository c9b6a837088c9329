// Ground-truth boxes, change semantics, determinism, the dataset layout and its reader.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "semloc/io/dataset.h"
#include "semloc/io/image.h"
#include "semloc/synth/generator.h"
#include "semloc/util/error.h"
#include "synth/synth_test_util.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;
using test::smallSynthOptions;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SynthBoxes, BoxesContainVisiblePixelsAndLieInsideTheImage) {
  const SynthGenerator gen(smallSynthOptions({"td_yaw", "iva_ARtag"}, 2, 4));
  int boxes = 0;
  for (size_t s = 0; s < gen.sessionCount(); ++s) {
    for (int f = 0; f < gen.path(s).frames; ++f) {
      const SynthFrame fr = gen.renderFrame(s, f);
      for (const auto& [ids, gt] :
           {std::pair{&fr.ids_gray, &fr.gt_gray}, std::pair{&fr.ids_raw, &fr.gt_raw}}) {
        std::map<int, int> count;
        for (int y = 0; y < ids->rows; ++y)
          for (int x = 0; x < ids->cols; ++x) ++count[ids->at<uint16_t>(y, x)];
        for (const GtBox& b : *gt) {
          ++boxes;
          EXPECT_GE(b.box.x, 0.f);
          EXPECT_GE(b.box.y, 0.f);
          EXPECT_LE(b.box.x + b.box.width, ids->cols);
          EXPECT_LE(b.box.y + b.box.height, ids->rows);
          EXPECT_GT(count[b.object_id], 0) << "box for an invisible object";
          EXPECT_EQ(count[b.object_id], b.pixels);
          for (int y = 0; y < ids->rows; ++y)
            for (int x = 0; x < ids->cols; ++x)
              if (ids->at<uint16_t>(y, x) == b.object_id) {
                ASSERT_TRUE(x >= b.box.x && x <= b.box.x + b.box.width && y >= b.box.y &&
                            y <= b.box.y + b.box.height)
                    << "visible pixel (" << x << ", " << y << ") of object " << b.object_id
                    << " outside its box";
              }
        }
      }
    }
  }
  EXPECT_GT(boxes, 20);
}

TEST(SynthBoxes, NoBoxForAFullyOccludedObject) {
  const SynthGenerator gen(smallSynthOptions({"td_yaw"}, 2, 2));
  const Session& s = gen.session(1);
  const Rigid3 pose = gen.path(1).pose(0);
  const SynthFrame before = gen.renderWith(s.state, s.lighting, pose, 1);
  int labelled = 0;
  for (const GtBox& b : before.gt_gray) labelled += b.class_id >= 0;
  ASSERT_GT(labelled, 0);
  // A big unlabelled screen 20 cm in front of the camera hides everything.
  SceneState occluded = s.state;
  SceneObject screen;
  screen.id = 60000;
  screen.kind = "stowage";
  BoxPart p;
  p.half = {3, 3, 0.01};
  p.tex_front = p.tex_side = 0;
  screen.parts.push_back(p);
  screen.pose = pose;
  screen.pose.translation() += pose.rotation().col(2) * 0.2;
  occluded.objects.push_back(screen);
  const SynthFrame after = gen.renderWith(occluded, s.lighting, pose, 1);
  for (const GtBox& b : after.gt_gray)
    EXPECT_LT(b.class_id, 0) << "box for occluded " << b.object_id;
  for (const GtBox& b : after.gt_raw)
    EXPECT_LT(b.class_id, 0) << "box for occluded " << b.object_id;
}

TEST(SynthChanges, NoneDiffersFromYear0OnlyByLightingAndNoise) {
  SynthOptions o = smallSynthOptions({"td_roll", "iva_kibo_rot"}, 3, 2);
  o.changes = ChangeLevel::kNone;
  const SynthGenerator gen(o);
  const SceneState& y0 = gen.world().year0;
  for (size_t s = 1; s < gen.sessionCount(); ++s) {
    const Session& q = gen.session(s);
    EXPECT_TRUE(q.changes.empty());
    EXPECT_TRUE(q.regions.empty());
    ASSERT_EQ(q.state.objects.size(), y0.objects.size());
    for (size_t i = 0; i < y0.objects.size(); ++i) {
      EXPECT_EQ(q.state.objects[i].id, y0.objects[i].id);
      EXPECT_TRUE(q.state.objects[i].pose.isApprox(y0.objects[i].pose, 0));
    }
    for (int f = 0; f < gen.path(s).frames; ++f) {
      const SynthFrame a = gen.renderFrame(s, f);
      const SynthFrame b = gen.renderWith(y0, Lighting{}, a.T_world_cam, 99);
      EXPECT_EQ(cv::countNonZero(a.ids_raw != b.ids_raw), 0);
      EXPECT_EQ(cv::countNonZero(a.ids_gray != b.ids_gray), 0);
      EXPECT_GT(cv::norm(a.gray, b.gray, cv::NORM_L1), 0.0);  // lighting and noise differ
    }
  }
}

// Seeds 1-4: a single seed had hidden that some sessions remove nothing (below).
void checkHeavyChangesAreListed(uint64_t seed) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  SynthOptions o = smallSynthOptions({"td_yaw", "iva_kibo_trans", "iva_ARtag"}, 3, 2);
  o.changes = ChangeLevel::kHeavy;
  o.seed = seed;
  const SynthGenerator gen(o);
  int sessions_removing = 0;
  const SceneState& y0 = gen.world().year0;
  int changed_seen = 0;
  for (size_t s = 1; s < gen.sessionCount(); ++s) {
    const Session& q = gen.session(s);
    const std::set<int> changed = q.changedIds();
    EXPECT_GE(changed.size(), 4u) << q.name;
    bool flipped = false, moved = false, added = false, removed = false;
    for (const auto& c : q.changes) {
      flipped |= c.change == "flipped";
      moved |= c.change == "moved";
      added |= c.change == "added";
      removed |= c.change == "removed";
    }
    // Version 2: an added bag may find no free spot on a crowded wall; the rack fronts always get
    // additions (labels, tape, papers, strapped stowage) then.
    for (const auto& r : q.regions)
      added |= r.change == "label_added" || r.change == "tape_added" || r.change == "paper_added" ||
               r.change == "strapped";
    // A removal needs a movable object within 1.6 m of the view: some sessions have none (seed
    // 3's td_yaw), so removals are asserted over the sessions.
    EXPECT_TRUE(flipped && moved && added) << q.name;
    sessions_removing += removed;
    // Objects not listed are untouched.
    for (const SceneObject& o0 : y0.objects) {
      const SceneObject* oq = q.state.find(o0.id);
      if (changed.count(o0.id)) continue;
      ASSERT_NE(oq, nullptr) << o0.name << " vanished without being listed";
      EXPECT_TRUE(oq->pose.isApprox(o0.pose, 0)) << o0.name << " moved without being listed";
    }
    for (const SceneObject& oq : q.state.objects)
      if (!y0.find(oq.id)) {
        EXPECT_TRUE(changed.count(oq.id)) << oq.name << " added, not listed";
      }
    // Object-id renders differ only where a listed object is (or was).
    std::set<int> differing;
    for (int f = 0; f < gen.path(s).frames; ++f) {
      const SynthFrame a = gen.renderFrame(s, f);
      const SynthFrame b = gen.renderWith(y0, q.lighting, a.T_world_cam, 1);
      for (int y = 0; y < a.ids_raw.rows; ++y)
        for (int x = 0; x < a.ids_raw.cols; ++x) {
          const int ia = a.ids_raw.at<uint16_t>(y, x), ib = b.ids_raw.at<uint16_t>(y, x);
          if (ia == ib) continue;
          ASSERT_TRUE(changed.count(ia) || changed.count(ib))
              << q.name << " frame " << f << ": pixel (" << x << ", " << y << ") changed from "
              << ib << " to " << ia << ", neither listed in changes.json";
          if (changed.count(ia)) differing.insert(ia);
          if (changed.count(ib)) differing.insert(ib);
        }
    }
    changed_seen += static_cast<int>(differing.size());
    EXPECT_GE(differing.size(), 2u) << q.name << ": the changes should be in view";
  }
  EXPECT_GT(changed_seen, 6);
  EXPECT_GE(sessions_removing, 1);
}

TEST(SynthChanges, HeavyChangesExactlyTheListedObjects) {
  for (uint64_t seed = 1; seed <= 4; ++seed) checkHeavyChangesAreListed(seed);
}

// The changed-pixel ground truth is exact: rendered with the same lighting and noise, a heavy
// session and year 0 agree bit for bit wherever the mask written for the frame is 0, and every
// rack-front region listed in changes.json (and in view) renders differently.
// Where each undistorted pixel samples the raw image (the rectification's map).
cv::Mat rawPositions(const SynthGenerator& gen) {
  const Camera& g = gen.grayCamera();
  cv::Mat pos(g.height, g.width, CV_32FC2);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d p = gen.rawCamera().normalizedToPixel(g.pixelToNormalized({x, y}));
      pos.at<cv::Vec2f>(y, x) = {static_cast<float>(p.x()), static_cast<float>(p.y())};
    }
  return pos;
}

// Whether a changed object is within 2 px of (x, y) in the undistorted ids, or within 2 raw
// pixels of where it samples the raw image: bilinear rectification mixes raw neighbours, and
// near the border, where rectification stretches the raw image, one raw pixel spans more than
// two undistorted ones.
bool nearChanged(const SynthFrame& a, const SynthFrame& b, const cv::Mat& raw_pos,
                 const std::set<int>& changed, int x, int y) {
  const auto listed = [&](const cv::Mat& ids, int xx, int yy) {
    xx = std::clamp(xx, 0, ids.cols - 1);
    yy = std::clamp(yy, 0, ids.rows - 1);
    return changed.count(ids.at<uint16_t>(yy, xx)) > 0;
  };
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      if (listed(a.ids_gray, x + dx, y + dy) || listed(b.ids_gray, x + dx, y + dy)) return true;
  const cv::Vec2f p = raw_pos.at<cv::Vec2f>(y, x);
  const int rx = static_cast<int>(std::floor(p[0])), ry = static_cast<int>(std::floor(p[1]));
  for (int dy = -2; dy <= 3; ++dy)
    for (int dx = -2; dx <= 3; ++dx)
      if (listed(a.ids_raw, rx + dx, ry + dy) || listed(b.ids_raw, rx + dx, ry + dy)) return true;
  return false;
}

// Checks one seed; adds the kinds of change it saw in view to `kinds`.
void checkChangedPixelGroundTruth(uint64_t seed, std::set<std::string>& kinds) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  SynthOptions o = smallSynthOptions({"td_yaw", "iva_kibo_rot"}, 3, 2);
  o.changes = ChangeLevel::kHeavy;
  o.seed = seed;
  const SynthGenerator gen(o);
  const cv::Mat raw_pos = rawPositions(gen);
  const SceneState& y0 = gen.world().year0;
  int regions_checked = 0;
  for (size_t s = 1; s < gen.sessionCount(); ++s) {
    const Session& q = gen.session(s);
    ASSERT_GE(q.regions.size(), 10u) << q.name << ": rack fronts should change when heavy";
    const std::set<int> changed = q.changedIds();
    for (int f = 0; f < gen.path(s).frames; ++f) {
      const Rigid3 pose = gen.path(s).pose(f);
      const SynthFrame a = gen.renderWith(q.state, q.lighting, pose, 7);
      const SynthFrame b = gen.renderWith(y0, q.lighting, pose, 7);
      std::map<int, std::pair<double, int>> diff;  // region id -> (sum |a - b|, pixels)
      for (int y = 0; y < a.ids_gray.rows; ++y)
        for (int x = 0; x < a.ids_gray.cols; ++x) {
          const int ia = a.ids_gray.at<uint16_t>(y, x), ib = b.ids_gray.at<uint16_t>(y, x);
          const bool listed = changed.count(ia) || changed.count(ib);
          const int d = std::abs(a.gray.at<uint8_t>(y, x) - b.gray.at<uint8_t>(y, x));
          if (!listed) {
            // Unlisted content renders identically (only pixels away from changed ones are
            // compared: nearChanged).
            if (!nearChanged(a, b, raw_pos, changed, x, y)) {
              ASSERT_EQ(d, 0) << q.name << " frame " << f << ": unlisted pixel (" << x << ", " << y
                              << ") differs";
            }
          } else if (changed.count(ia)) {
            diff[ia].first += d;
            ++diff[ia].second;
          }
        }
      for (const RegionChange& r : q.regions) {
        const auto it = diff.find(r.id);
        if (it == diff.end() || it->second.second < 150) continue;
        EXPECT_GT(it->second.first / it->second.second, 2.0)
            << q.name << ": region " << r.id << " (" << r.change << ") renders as in year 0";
        ++regions_checked;
        kinds.insert(r.change);
      }
    }
  }
  EXPECT_GT(regions_checked, 10);
}

// Seeds 1-4: seeds 2-4 have changed content at the image border, where the undistorted 2 px
// window alone was too small. The kinds of change are counted over the four seeds: with most
// drawers re-drawn (heavy), one seed's six frames may show only three kinds.
TEST(SynthChanges, ChangedPixelGroundTruthIsExact) {
  std::set<std::string> kinds;
  for (uint64_t seed = 1; seed <= 4; ++seed) checkChangedPixelGroundTruth(seed, kinds);
  EXPECT_GE(kinds.size(), 5u) << "kinds of change seen in view";
}

TEST(SynthDataset, ChangedMasksAreWrittenOnRequest) {
  test::TempDir tmp;
  SynthOptions o = smallSynthOptions({"td_yaw"}, 2, 2);
  o.changed_masks = true;
  generateSynthDataset(o, tmp / "d");
  const auto list = readImageList(tmp / "d" / "td_yaw" / "gray.txt");
  ASSERT_EQ(list.size(), 2u);
  const fs::path m = tmp / "d" / "td_yaw" / "changed" / (std::to_string(list[0].first) + ".png");
  const cv::Mat mask = loadGray(m);
  EXPECT_EQ(mask.size(), cv::Size(640, 440));
  EXPECT_GT(cv::countNonZero(mask == 128), 1000) << "changed rack fronts in view";
  EXPECT_TRUE(
      fs::exists(tmp / "d" / "td_yaw" / "changed_raw" / (std::to_string(list[0].first) + ".png")));
}

TEST(SynthDataset, SameSeedSameFilesDifferentSeedDifferentScene) {
  test::TempDir tmp;
  SynthOptions o = smallSynthOptions({"td_roll", "iva_ARtag"}, 2, 3);
  o.stats_frames = 1;
  generateSynthDataset(o, tmp / "a");
  o.threads = 1;  // output must not depend on the thread count
  generateSynthDataset(o, tmp / "b");
  o.seed = 2;
  generateSynthDataset(o, tmp / "c");
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(tmp / "a")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), tmp / "a");
    ASSERT_TRUE(fs::exists(tmp / "b" / rel)) << rel;
    EXPECT_EQ(slurp(e.path()), slurp(tmp / "b" / rel)) << rel << " differs with the same seed";
    ++files;
  }
  EXPECT_GT(files, 20);
  const auto sa = nlohmann::json::parse(slurp(tmp / "a" / "scene.json"));
  const auto sc = nlohmann::json::parse(slurp(tmp / "c" / "scene.json"));
  EXPECT_NE(sa["objects"].dump(), sc["objects"].dump());
  const std::string img =
      "td_roll/gray/" + std::to_string(SynthGenerator(o).timestamp(1, 0)) + ".png";
  EXPECT_NE(slurp(tmp / "a" / img), slurp(tmp / "c" / img));
}

// The files of a tiny dataset, hashed (FNV-1a over each file's relative path and bytes, in path
// order) against the value recorded with g++ at generator version 3. The sanitizer builds use
// clang, which once drew the random numbers of a call's arguments in another order and rendered
// another scene from the same seed (issue 19): the output must not depend on the compiler. An
// intended change of the generator bumps kSynthGeneratorVersion and records the new value here.
TEST(SynthDataset, FilesDoNotDependOnTheCompiler) {
  test::TempDir tmp;
  SynthOptions o = smallSynthOptions({"td_roll"}, 1, 2);
  generateSynthDataset(o, tmp / "d");
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(tmp / "d"))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), tmp / "d"));
  std::sort(files.begin(), files.end());
  uint64_t h = 0xcbf29ce484222325ull;
  const auto add = [&h](const std::string& bytes) {
    for (const unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  };
  for (const auto& f : files) {
    add(f.generic_string());
    add(slurp(tmp / "d" / f));
  }
  EXPECT_GT(files.size(), 10u);
  EXPECT_EQ(kSynthGeneratorVersion, 3);
  EXPECT_EQ(h, 0xfb34ec0ed13d21c7ull) << std::hex << "dataset hash 0x" << h;
}

class SynthWritten : public ::testing::Test {
 protected:
  struct Folder {
    fs::path path;
  };
  static void SetUpTestSuite() {
    dir_ = new Folder{fs::temp_directory_path() /
                      ("semloc_test_SynthWritten_" + std::to_string(::getpid()))};
    fs::remove_all(dir_->path);
    SynthOptions o = smallSynthOptions({"td_pitch", "iva_ARtag"}, 3, 4);
    generateSynthDataset(o, dir_->path);
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_->path);
    delete dir_;
    dir_ = nullptr;
  }
  static inline Folder* dir_ = nullptr;
};

TEST_F(SynthWritten, LayoutIsTheAstrobeeProcessedLayout) {
  const fs::path root = dir_->path;
  ASSERT_TRUE(fs::exists(root / "scene.json"));
  const auto scene = nlohmann::json::parse(slurp(root / "scene.json"));
  EXPECT_EQ(scene["generator"]["version"], kSynthGeneratorVersion);
  for (const char* seq : {"map_survey", "td_pitch", "iva_ARtag"}) {
    for (const char* f :
         {"gray.txt", "groundtruth.txt", "distorted_calib.txt", "undistorted_calib.txt",
          "detections_gt.json", "detections.json", "changes.json"})
      EXPECT_TRUE(fs::exists(root / seq / f)) << seq << "/" << f;
    const auto list = readImageList(root / seq / "gray.txt");
    ASSERT_FALSE(list.empty());
    for (const auto& [ts, rel] : list) {
      EXPECT_EQ(rel, "gray/" + std::to_string(ts) + ".png");
      EXPECT_EQ(imageSize(root / seq / rel), cv::Size(640, 440));
      EXPECT_EQ(imageSize(root / seq / "gray_raw" / (std::to_string(ts) + ".png")),
                cv::Size(640, 480));
    }
    const Trajectory gt = readTrajectory(root / seq / "groundtruth.txt");
    EXPECT_EQ(gt.size(), list.size());
    const DetectionSet det = loadDetections(root / seq / "detections.json");
    EXPECT_TRUE(det.meta.contains("rates"));
  }
  // 5 Hz timestamps.
  const Trajectory gt = readTrajectory(root / "td_pitch" / "groundtruth.txt");
  EXPECT_EQ(gt[1].timestamp_ns - gt[0].timestamp_ns, 200000000);
}

TEST_F(SynthWritten, ReaderReadsBothImageFolders) {
  const fs::path root = dir_->path;
  const auto seqs = listSequences(root);
  EXPECT_EQ(seqs.size(), 3u);
  const SequenceData g = readSequence(root / "td_pitch");
  ASSERT_TRUE(g.camera.has_value());
  EXPECT_EQ(g.camera->model, CameraModel::kPinhole);
  EXPECT_EQ(g.camera->width, 640);
  EXPECT_EQ(g.camera->height, 440);
  EXPECT_DOUBLE_EQ(g.camera->cx, 319.5);
  EXPECT_EQ(g.frames.size(), 3u);
  EXPECT_TRUE(g.has_groundtruth);
  for (const auto& f : g.frames) {
    EXPECT_TRUE(f.T_world_cam.has_value());
    EXPECT_TRUE(fs::exists(f.image));
  }
  ASSERT_TRUE(g.detections.has_value());
  EXPECT_TRUE(g.detections->contains(g.frames[0].key));
  SequenceReadOptions ro;
  ro.image_folder = "gray_raw";
  const SequenceData r = readSequence(root / "td_pitch", ro);
  ASSERT_TRUE(r.camera.has_value());
  EXPECT_EQ(r.camera->model, CameraModel::kFov);
  EXPECT_EQ(r.camera->height, 480);
  EXPECT_NEAR(r.camera->w, Camera::astrobeeNavCam().w, 1e-6);
  EXPECT_TRUE(r.detections->contains(r.frames[0].key));
  EXPECT_THROW(readSequence(root / "nope"), InputError);
}

TEST_F(SynthWritten, GroundTruthFileMatchesTheRenders) {
  SynthOptions o = smallSynthOptions({"td_pitch", "iva_ARtag"}, 3, 4);
  const SynthGenerator gen(o);
  const DetectionSet gt = loadDetections(dir_->path / "iva_ARtag" / "detections_gt.json");
  const SynthFrame f = gen.renderFrame(2, 1);
  const auto& boxes = gt.find("gray/" + std::to_string(f.timestamp_ns) + ".png");
  size_t labelled = 0;
  for (const GtBox& b : f.gt_gray) labelled += b.class_id >= 0;
  EXPECT_EQ(boxes.size(), labelled);
  EXPECT_GT(labelled, 0u);  // the dock at least
}

TEST(SynthCli, WritesADatasetAndRejectsBadOptions) {
  test::TempDir tmp;
  const std::string cli = SEMLOC_CLI;
  const std::string ok = cli + " synth --out " + (tmp / "d").string() +
                         " --frames 2 --map-frames 2 --sequences td_yaw --stats-frames 0" + " > " +
                         (tmp / "log").string() + " 2>&1";
  EXPECT_EQ(std::system(ok.c_str()), 0) << slurp(tmp / "log");
  EXPECT_TRUE(fs::exists(tmp / "d" / "td_yaw" / "gray.txt"));
  EXPECT_NE(slurp(tmp / "log").find("wrote 2 sequences"), std::string::npos);
  for (const char* bad :
       {" --size 800x600", " --sequences td_nope", " --changes some", " --frames 0"}) {
    const std::string cmd =
        cli + " synth --out " + (tmp / "e").string() + bad + " > /dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) != 0) << bad;
  }
}

TEST(SynthRender, MotionBlurSmoothsMovingFramesAndKeepsGeometry) {
  SynthOptions o = smallSynthOptions({"ff_return_journey_forward"}, 4, 2);
  o.noise_sigma = 0;
  const SynthGenerator sharp(o);
  o.motion_blur_samples = 4;
  o.exposure_s = 0.15;
  const SynthGenerator blurred(o);
  const SynthFrame a = sharp.renderFrame(1, 2), b = blurred.renderFrame(1, 2);
  EXPECT_TRUE(a.T_world_cam.isApprox(b.T_world_cam));
  EXPECT_EQ(cv::countNonZero(a.ids_raw != b.ids_raw), 0);  // ids at the frame time
  auto energy = [](const cv::Mat& img) {
    cv::Mat lap;
    cv::Laplacian(img, lap, CV_32F);
    return cv::norm(lap, cv::NORM_L1);
  };
  EXPECT_LT(energy(b.gray), 0.9 * energy(a.gray));
}

TEST(SynthTextures, ProceduralPanelsWhenAskedFor) {
  const TextureFactory f(resolveSynthTextureDir(kProceduralTextures));
  EXPECT_FALSE(f.usesRealImages());
  EXPECT_THROW(TextureFactory("/nonexistent/folder"), InputError);
  SynthRng rng(1);
  const cv::Mat panel = f.rackPanel(rng, 555, 1050);
  cv::Scalar mean, sd;
  cv::meanStdDev(panel, mean, sd);
  EXPECT_GT(sd[0], 20.0);
  SynthRng a(5), b(5);
  EXPECT_EQ(cv::norm(f.rackPanel(a, 300, 300), f.rackPanel(b, 300, 300), cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace semloc
