// Astrobee sparse maps in and out: io/astrobee_map_file (the file) and map/astrobee_map (the
// conversion), `semloc map import-astrobee | export-astrobee`, and localize refusing maps of
// Astrobee features semloc cannot reproduce.
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>

#include "map/synthetic_scene.h"
#include "semloc/io/astrobee_map.pb.h"
#include "semloc/io/astrobee_map_file.h"
#include "semloc/localization/localizer.h"
#include "semloc/map/astrobee_map.h"
#include "semloc/map/map_builder.h"
#include "semloc/map/map_file.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;
namespace pb = astrobee_proto;

// Bumble's nav_cam as Astrobee's maps hold it (FOV model).
constexpr double kF = 608.8, kCx = 632.5, kCy = 549.3, kW = 0.998;
constexpr int kWidth = 1280, kHeight = 960;

// Astrobee's camera::CameraParameters::Convert<UNDISTORTED_C, DISTORTED> for the FOV model,
// written from its published formula: the pixel of an undistorted centred feature.
Eigen::Vector2d astrobeeDistortedPixel(const Eigen::Vector2d& undistorted_c) {
  const Eigen::Vector2d norm = undistorted_c / kF;
  const double ru = norm.norm();
  const double rd = std::atan(ru * 2 * std::tan(kW / 2)) / kW;
  const double conv = ru > 1e-5 ? rd / ru : 1.0;
  return Eigen::Vector2d(kCx, kCy) + conv * norm * kF;
}

struct TestMapSpec {
  std::string detector = "SURF";
  int depth = CV_32F;
  int descriptor_bytes = 256;  // 64 floats
  bool vocabulary = false;
  int frames = 5;
  int landmarks = 60;
};

// Writes an Astrobee map the way Astrobee's SparseMap::Save does (size-prefixed messages), with
// exact synthetic geometry: landmarks in front of the cameras, each frame's features the
// landmarks' exact projections (undistorted, centred) plus a few unmatched ones.
class AstrobeeMapWriter {
 public:
  explicit AstrobeeMapWriter(const TestMapSpec& spec) : spec_(spec) {}

  void write(const fs::path& path) {
    std::string bytes;
    {
      google::protobuf::io::StringOutputStream s(&bytes);
      google::protobuf::io::CodedOutputStream out(&s);
      auto put = [&](const google::protobuf::MessageLite& m) {
        out.WriteVarint32(static_cast<uint32_t>(m.ByteSizeLong()));
        m.SerializeWithCachedSizes(&out);
      };
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(-1, 1);
      std::vector<Eigen::Vector3d> points;
      for (int i = 0; i < spec_.landmarks; ++i)
        points.emplace_back(1.2 * u(rng), 0.9 * u(rng), 3.0 + 0.5 * u(rng));
      std::vector<std::vector<std::pair<int, int>>> matches(points.size());
      std::vector<pb::Frame> frames;
      for (int fi = 0; fi < spec_.frames; ++fi) {
        // World-to-camera: a small rotation about y and a sideways translation.
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(0.05 * (fi - 2), Eigen::Vector3d::UnitY()).toRotationMatrix();
        const Eigen::Vector3d t(0.1 * fi - 0.2, 0.02 * fi, 0.05);
        pb::Frame f;
        f.set_name("images/" + std::to_string(1563961230 + fi) + ".25.jpg");
        for (size_t li = 0; li < points.size(); ++li) {
          const Eigen::Vector3d pc = R * points[li] + t;
          const Eigen::Vector2d c(kF * pc.x() / pc.z(), kF * pc.y() / pc.z());
          const Eigen::Vector2d px = astrobeeDistortedPixel(c);
          if (px.x() < 5 || px.y() < 5 || px.x() > kWidth - 5 || px.y() > kHeight - 5) continue;
          matches[li].push_back({fi, f.feature_size()});
          addFeature(f, c, rng);
        }
        for (int k = 0; k < 4; ++k) addFeature(f, {300 * u(rng), 200 * u(rng)}, rng);
        pb::Affine3d* a = f.mutable_pose();
        a->set_r00(R(0, 0)), a->set_r01(R(0, 1)), a->set_r02(R(0, 2));
        a->set_r10(R(1, 0)), a->set_r11(R(1, 1)), a->set_r12(R(1, 2));
        a->set_r20(R(2, 0)), a->set_r21(R(2, 1)), a->set_r22(R(2, 2));
        a->set_t0(t.x()), a->set_t1(t.y()), a->set_t2(t.z());
        frames.push_back(f);
      }
      pb::Map h;
      h.set_detector_name(spec_.detector);
      h.set_descriptor_depth(spec_.depth);
      h.set_num_frames(spec_.frames);
      int kept = 0;
      for (const auto& m : matches) kept += m.size() >= 2;
      h.set_num_landmarks(kept);
      h.set_histogram_equalization(1);
      if (spec_.vocabulary) h.set_vocab_db(pb::Map::BINARYDB);
      pb::CameraModel* c = h.mutable_camera();
      c->add_focal_length(kF), c->add_focal_length(kF);
      c->add_optical_offset(kCx), c->add_optical_offset(kCy);
      c->add_distorted_image_size(kWidth), c->add_distorted_image_size(kHeight);
      c->add_undistorted_image_size(1500), c->add_undistorted_image_size(1200);
      c->add_distortion(kW);
      put(h);
      for (const auto& f : frames) put(f);
      for (size_t li = 0; li < points.size(); ++li) {
        if (matches[li].size() < 2) continue;
        pb::Landmark l;
        l.mutable_loc()->set_x(points[li].x());
        l.mutable_loc()->set_y(points[li].y());
        l.mutable_loc()->set_z(points[li].z());
        for (const auto& [fi, k] : matches[li]) {
          pb::Matching* m = l.add_match();
          m->set_camera_id(fi);
          m->set_feature_id(k);
        }
        put(l);
      }
      if (spec_.vocabulary) writeVocabulary(put);
    }
    writeFileAtomic(path, bytes);
  }

 private:
  void addFeature(pb::Frame& f, const Eigen::Vector2d& c, std::mt19937& rng) {
    pb::Feature* x = f.add_feature();
    x->set_x(c.x());
    x->set_y(c.y());
    std::string d(static_cast<size_t>(spec_.descriptor_bytes), '\0');
    if (spec_.depth == CV_32F) {
      std::normal_distribution<float> n;
      std::vector<float> v(d.size() / 4);
      float norm = 0;
      for (float& e : v) {
        e = n(rng);
        norm += e * e;
      }
      for (float& e : v) e /= std::sqrt(norm);
      std::memcpy(d.data(), v.data(), d.size());
    } else {
      for (char& b : d) b = static_cast<char>(rng() & 0xff);
    }
    x->set_description(d);
  }

  template <class Put>
  void writeVocabulary(Put& put) {
    pb::DBoWVocab v;
    v.set_k(2), v.set_l(1), v.set_scoring_type(0), v.set_weighting_type(0);
    v.set_num_nodes(2), v.set_num_words(2);
    put(v);
    for (int i = 1; i <= 2; ++i) {
      pb::DBoWNode n;
      n.set_node_id(i), n.set_parent_id(0), n.set_weight(0.5), n.set_feature(std::string(64, 'a'));
      put(n);
    }
    for (int i = 0; i < 2; ++i) {
      pb::DBoWWord w;
      w.set_word_id(i), w.set_node_id(i + 1);
      put(w);
    }
    pb::DBoWDB db;
    db.set_num_entries(spec_.frames), db.set_num_inverted_index(1);
    put(db);
    pb::DBoWInvertedIndexEntry e;
    e.set_word_id(0), e.set_entry_id(0), e.set_weight(0.25);
    put(e);
  }

  TestMapSpec spec_;
};

class AstrobeeMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("semloc_test_astrobee_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static AstrobeeImportOptions options() {
    AstrobeeImportOptions o;
    o.vocabulary.branching = 4;
    o.vocabulary.depth = 2;
    return o;
  }

  fs::path dir_;
};

void expectSameAstrobee(const AstrobeeMap& a, const AstrobeeMap& b, double px_tol) {
  EXPECT_EQ(a.detector, b.detector);
  EXPECT_EQ(a.descriptor_depth, b.descriptor_depth);
  EXPECT_EQ(a.histogram_equalization, b.histogram_equalization);
  EXPECT_EQ(a.camera.fx, b.camera.fx);
  EXPECT_EQ(a.camera.cx, b.camera.cx);
  EXPECT_EQ(a.camera.cy, b.camera.cy);
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.undistorted_width, b.camera.undistorted_width);
  EXPECT_EQ(a.camera.distortion, b.camera.distortion);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const AstrobeeFrame &fa = a.frames[i], &fb = b.frames[i];
    EXPECT_EQ(fa.name, fb.name);
    ASSERT_EQ(fa.size(), fb.size());
    for (size_t k = 0; k < fa.size(); ++k) EXPECT_LE((fa.points[k] - fb.points[k]).norm(), px_tol);
    EXPECT_EQ(cv::norm(fa.descriptors, fb.descriptors, cv::NORM_INF), 0.0);
    ASSERT_TRUE(fa.cam_t_world && fb.cam_t_world);
    EXPECT_LE((*fa.cam_t_world - *fb.cam_t_world).norm(), 1e-9);
  }
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (size_t i = 0; i < a.landmarks.size(); ++i) {
    EXPECT_EQ(a.landmarks[i].position, b.landmarks[i].position);
    EXPECT_EQ(a.landmarks[i].matches, b.landmarks[i].matches);
  }
}

void expectSameMap(const SparseMap& a, const SparseMap& b) {
  EXPECT_EQ(a.extractor.toJson(), b.extractor.toJson());
  EXPECT_EQ(a.descriptor_norm, b.descriptor_norm);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const MapFrame &fa = a.frames[i], &fb = b.frames[i];
    EXPECT_EQ(fa.name, fb.name);
    EXPECT_LE((fa.T_world_cam.matrix() - fb.T_world_cam.matrix()).norm(), 1e-9);
    ASSERT_EQ(fa.size(), fb.size());
    for (size_t k = 0; k < fa.size(); ++k) {
      EXPECT_NEAR(fa.keypoints[k].pt.x, fb.keypoints[k].pt.x, 1e-3);
      EXPECT_NEAR(fa.keypoints[k].pt.y, fb.keypoints[k].pt.y, 1e-3);
    }
    EXPECT_EQ(fa.landmark, fb.landmark);
    EXPECT_EQ(cv::norm(fa.descriptors, fb.descriptors, cv::NORM_INF), 0.0);
  }
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (size_t i = 0; i < a.landmarks.size(); ++i) {
    EXPECT_EQ(a.landmarks[i].position, b.landmarks[i].position);
    EXPECT_EQ(a.landmarks[i].observations, b.landmarks[i].observations);
  }
}

TEST_F(AstrobeeMapTest, AstrobeeWrittenMapRoundTripsAndReprojects) {
  const fs::path file = dir_ / "surf.map";
  AstrobeeMapWriter(TestMapSpec{}).write(file);
  const AstrobeeMap a = readAstrobeeMap(file);
  ASSERT_EQ(a.frames.size(), 5u);
  ASSERT_GT(a.landmarks.size(), 30u);
  const AstrobeeImportResult r = mapFromAstrobee(a, options(), file.string());
  const SparseMap& m = r.map;
  EXPECT_EQ(m.camera.model, CameraModel::kFov);
  EXPECT_EQ(m.extractor.toJson(), ExtractorOptions::surfDynamic().toJson());
  EXPECT_EQ(m.descriptor_norm, cv::NORM_L2);
  EXPECT_EQ(m.frames[0].descriptors.cols, 64);
  EXPECT_EQ(m.frames[1].timestamp_ns, 1563961231250000000);
  EXPECT_EQ(r.stats.observations, m.numObservations());
  EXPECT_FALSE(m.vocabulary.empty());
  EXPECT_EQ(astrobeeHistogramEqualization(m), 1);
  // Poses: camera-to-world, the inverse of Astrobee's world-to-camera.
  for (size_t i = 0; i < m.frames.size(); ++i) {
    const Rigid3 T_cw = m.frames[i].T_world_cam.inverse();
    EXPECT_LE((T_cw.linear() - a.frames[i].cam_t_world->leftCols<3>()).norm(), 1e-12);
    EXPECT_LE((T_cw.translation() - a.frames[i].cam_t_world->col(3)).norm(), 1e-12);
  }
  // Keypoints are the distorted pixels of Astrobee's features, and the landmarks reproject onto
  // them (Astrobee's formula, and semloc's camera).
  double worst_astrobee = 0, worst_semloc = 0;
  for (const Landmark& l : m.landmarks)
    for (const Observation& o : l.observations) {
      const MapFrame& f = m.frames[o.frame];
      const Eigen::Vector2d kp(f.keypoints[o.keypoint].pt.x, f.keypoints[o.keypoint].pt.y);
      const Eigen::Vector2d c = a.frames[o.frame].points[o.keypoint];
      worst_astrobee = std::max(worst_astrobee, (astrobeeDistortedPixel(c) - kp).norm());
      const Eigen::Vector3d pc = f.T_world_cam.inverse() * l.position;
      worst_semloc = std::max(worst_semloc, (m.camera.project(pc) - kp).norm());
    }
  EXPECT_LT(worst_astrobee, 1e-3);
  EXPECT_LT(worst_semloc, 1e-3);
  EXPECT_LT(r.stats.median_reprojection_px, 1e-3);

  // import -> save/load -> export -> import: the same frames, features, landmarks and poses.
  saveMap(dir_ / "imported.map", m);
  const fs::path out = dir_ / "exported.map";
  writeAstrobeeMap(out, mapToAstrobee(loadMap(dir_ / "imported.map"), "imported.map"));
  const AstrobeeMap b = readAstrobeeMap(out);
  expectSameAstrobee(a, b, 1e-3);
  expectSameMap(m, mapFromAstrobee(b, options(), out.string()).map);
}

TEST_F(AstrobeeMapTest, BinaryMapWithVocabularyImportsButDoesNotLocalize) {
  TestMapSpec spec;
  spec.detector = "ORGBRISK";
  spec.depth = CV_8U;
  spec.descriptor_bytes = 64;
  spec.vocabulary = true;
  const fs::path file = dir_ / "brisk.map";
  AstrobeeMapWriter(spec).write(file);
  const AstrobeeMap a = readAstrobeeMap(file);
  ASSERT_TRUE(a.vocabulary);
  EXPECT_EQ(a.vocabulary->nodes.size(), 2u);
  EXPECT_EQ(a.vocabulary->inverted_index.size(), 1u);
  const AstrobeeImportResult r = mapFromAstrobee(a, options(), file.string());
  EXPECT_EQ(r.map.descriptor_norm, cv::NORM_HAMMING);
  EXPECT_EQ(r.map.extractor.name, "astrobee-orgbrisk");
  EXPECT_NE(r.stats.vocabulary.find("dropped"), std::string::npos);
  EXPECT_EQ(foreignAstrobeeDetector(r.map), "ORGBRISK");
  const fs::path saved = dir_ / "brisk_semloc.map";
  saveMap(saved, r.map);
  const SparseMap loaded = loadMap(saved);
  EXPECT_EQ(foreignAstrobeeDetector(loaded), "ORGBRISK");
  try {
    Localizer loc(loaded, LocalizerOptions{});
    ADD_FAILURE() << "a map of ORGBRISK features was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ORGBRISK"), std::string::npos) << e.what();
  }
  // It exports back as ORGBRISK (Astrobee's own features), without the vocabulary.
  const fs::path out = dir_ / "back.map";
  writeAstrobeeMap(out, mapToAstrobee(loaded, saved.string()));
  AstrobeeMap b = readAstrobeeMap(out);
  EXPECT_FALSE(b.vocab_db);
  expectSameAstrobee(a, b, 1e-3);
  // The CLI: localize refuses it with one message naming the detector, exit 2.
  fs::create_directories(dir_ / "seq");
  const auto cli = test::runCli("localize --map " + saved.string() + " --sequence " +
                                (dir_ / "seq").string() + " --out " + (dir_ / "loc").string());
  EXPECT_EQ(cli.code, 2) << cli.output;
  EXPECT_NE(cli.output.find("ORGBRISK"), std::string::npos) << cli.output;
  EXPECT_NE(cli.output.find(saved.string()), std::string::npos) << cli.output;
  EXPECT_FALSE(fs::exists(dir_ / "loc"));
}

TEST_F(AstrobeeMapTest, BadInputsGiveOneErrorNamingTheFile) {
  const fs::path good = dir_ / "good.map";
  TestMapSpec spec;
  spec.vocabulary = true;  // a vocabulary after the landmarks, to cut into too
  spec.detector = "ORGBRISK";
  spec.depth = CV_8U;
  spec.descriptor_bytes = 64;
  AstrobeeMapWriter(spec).write(good);
  const std::string bytes = readFile(good);
  auto expectBad = [&](const std::string& content, const std::string& name) {
    const fs::path p = dir_ / name;
    writeFileAtomic(p, content);
    try {
      readAstrobeeMap(p);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  };
  for (double cut : {0.0001, 0.01, 0.3, 0.6, 0.9, 0.999})
    expectBad(bytes.substr(0, static_cast<size_t>(cut * static_cast<double>(bytes.size()))),
              "cut" + std::to_string(static_cast<int>(cut * 10000)) + ".map");
  expectBad(bytes.substr(0, bytes.size() - 1), "last_byte.map");
  expectBad(bytes + std::string("\x05junk", 5), "trailing.map");
  expectBad("", "empty.map");
  std::string corrupt = bytes;
  for (size_t i = 0; i < 6; ++i) corrupt[i] = '\xff';  // the header's size: not a varint32
  expectBad(corrupt, "corrupt_size.map");
  corrupt = bytes;
  corrupt[bytes.size() / 2] = '\x07';  // wire type 7 does not exist
  corrupt[bytes.size() / 2 + 1] = '\x07';
  expectBad(corrupt, "corrupt_body.map");
  // Wrong header: a semloc map, a text file, a header without its required fields.
  SparseMap tiny;
  tiny.camera = Camera::astrobeeNavCam();
  expectBad(serializeMap(tiny), "semloc.map");
  expectBad("this is not a map\n", "text.map");
  {
    pb::Map h;
    h.set_detector_name("SURF");
    std::string partial;
    google::protobuf::io::StringOutputStream s(&partial);
    google::protobuf::io::CodedOutputStream out(&s);
    out.WriteVarint32(static_cast<uint32_t>(h.ByteSizeLong()));
    h.SerializeWithCachedSizes(&out);
    out.Trim();
    expectBad(partial, "no_camera.map");
  }
  EXPECT_THROW(readAstrobeeMap(dir_ / "missing.map"), InputError);
  // A file that reads but does not convert: "SURF" with binary descriptors.
  AstrobeeMap not_surf = readAstrobeeMap(good);
  not_surf.detector = "SURF";
  try {
    mapFromAstrobee(not_surf, options(), good.string());
    ADD_FAILURE() << "SURF with binary descriptors was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a SURF map with descriptors of 64 bytes"),
              std::string::npos)
        << e.what();
  }

  // The CLI: exit 2 and nothing written, for a truncated file and for a missing one.
  const fs::path cut = dir_ / "cut6000.map", out = dir_ / "out.map";
  for (const fs::path& in : {cut, dir_ / "missing.map"}) {
    const auto r = test::runCli("map import-astrobee " + in.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(in.string()), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
  // Export of a map whose features Astrobee cannot extract: exit 2, nothing written.
  const auto imp = test::runCli("map import-astrobee " + good.string() + " -o " +
                                (dir_ / "semloc.map").string());
  ASSERT_EQ(imp.code, 0) << imp.output;
  SparseMap orb = loadMap(dir_ / "semloc.map");
  orb.extractor = ExtractorOptions{};
  orb.extractor.name = "orb";
  saveMap(dir_ / "orb.map", orb);
  const auto ex =
      test::runCli("map export-astrobee " + (dir_ / "orb.map").string() + " -o " + out.string());
  EXPECT_EQ(ex.code, 2) << ex.output;
  EXPECT_NE(ex.output.find("'orb'"), std::string::npos) << ex.output;
  EXPECT_FALSE(fs::exists(out));
}

// A semloc map built from a small rendered sequence (SURF) exports to Astrobee's format and
// re-imports with the same frames, keypoints, descriptors, landmarks and poses, by the CLI.
TEST_F(AstrobeeMapTest, BuiltMapExportsAndReimports) {
  SEMLOC_REQUIRE_SHARED();
  const fs::path seq = dir_ / "seq";
  test::SyntheticScene::make().write(seq, 5);
  MapBuildOptions o;
  o.extractor = ExtractorOptions{};
  o.extractor.name = "surf";
  o.extractor.max_features = 600;
  o.vocabulary.depth = 2;
  SequenceSource src;
  src.dir = seq;
  const SparseMap built = buildMap(loadMapSequence(src), o).map;
  ASSERT_GT(built.landmarks.size(), 50u);
  EXPECT_EQ(astrobeeHistogramEqualization(built), -1);
  EXPECT_EQ(mapToAstrobee(built, "built").histogram_equalization, 0);
  saveMap(dir_ / "built.map", built);
  const fs::path exported = dir_ / "built_astrobee.map", back = dir_ / "back.map";
  auto r = test::runCli("map export-astrobee " + (dir_ / "built.map").string() + " -o " +
                        exported.string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = test::runCli("map import-astrobee " + exported.string() + " -o " + back.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const SparseMap m = loadMap(back);
  EXPECT_EQ(m.camera.model, built.camera.model);
  EXPECT_EQ(m.camera.fx, built.camera.fx);
  EXPECT_EQ(m.camera.cx, built.camera.cx);
  ASSERT_EQ(m.frames.size(), built.frames.size());
  for (size_t i = 0; i < m.frames.size(); ++i) {
    const MapFrame &a = built.frames[i], &b = m.frames[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_LE((a.T_world_cam.matrix() - b.T_world_cam.matrix()).norm(), 1e-9);
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) {
      EXPECT_NEAR(a.keypoints[k].pt.x, b.keypoints[k].pt.x, 1e-3);
      EXPECT_NEAR(a.keypoints[k].pt.y, b.keypoints[k].pt.y, 1e-3);
      EXPECT_FLOAT_EQ(a.keypoints[k].size, b.keypoints[k].size);
      EXPECT_FLOAT_EQ(a.keypoints[k].angle, b.keypoints[k].angle);
    }
    EXPECT_EQ(a.landmark, b.landmark);
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
  }
  ASSERT_EQ(m.landmarks.size(), built.landmarks.size());
  for (size_t i = 0; i < m.landmarks.size(); ++i) {
    EXPECT_EQ(m.landmarks[i].position, built.landmarks[i].position);
    EXPECT_EQ(m.landmarks[i].observations, built.landmarks[i].observations);
  }
  // A SURF map (semloc's features, Astrobee's detector settings) localizes, as the built one.
  EXPECT_NO_THROW(requireReproducibleFeatures(m, back.string()));
  double rate[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const fs::path map = i == 0 ? dir_ / "built.map" : back,
                   out = dir_ / ("loc" + std::to_string(i));
    r = test::runCli("localize --map " + map.string() + " --sequence " + seq.string() +
                     " --mode baseline --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    rate[i] = nlohmann::json::parse(readFile(out / "summary.json"))["summary"]["success_rate"];
  }
  EXPECT_GE(rate[1], 0.8);
  EXPECT_GE(rate[1], rate[0] - 0.2);
}

// The Astrobee record a map keeps in its build settings is outside input (a map file): its
// integers are refused beyond int's range instead of cast unchecked (undefined behaviour).
TEST(AstrobeeRecord, WideNumbersAreRefusedNotCast) {
  SparseMap m;
  m.extractor.name = "surf";
  m.camera.width = 64;
  m.camera.height = 48;
  m.camera.fx = m.camera.fy = 50;
  for (const char* key : {"histogram_equalization", "orgbrisk_threshold"}) {
    m.build = {{"astrobee", {{key, 1e20}}}};
    try {
      mapToAstrobee(m, "wide.map");
      ADD_FAILURE() << key << " 1e20 was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("wide.map: Astrobee record ") + key),
                std::string::npos)
          << e.what();
    }
  }
  m.build = {{"astrobee", {{"undistorted_size", {1e20, 48}}}}};
  EXPECT_THROW(mapToAstrobee(m, "wide.map"), InputError);
  m.build = {{"astrobee", {{"histogram_equalization", 1}, {"undistorted_size", {70, 50}}}}};
  const AstrobeeMap a = mapToAstrobee(m, "ok.map");
  EXPECT_EQ(a.histogram_equalization, 1);
  EXPECT_EQ(a.camera.undistorted_width, 70);
}

}  // namespace
}  // namespace semloc
