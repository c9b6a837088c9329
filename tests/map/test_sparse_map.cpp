#include <gtest/gtest.h>

#include "semloc/map/map_file.h"
#include "semloc/map/map_ops.h"
#include "semloc/map/sparse_map.h"
#include "semloc/semantic/classes.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

// A tiny hand-made map: two frames, three keypoints each, one landmark seen in both.
SparseMap tinyMap(bool integer_descriptors) {
  SparseMap m;
  m.camera.width = 640;
  m.camera.height = 480;
  m.camera.fx = m.camera.fy = 500;
  m.camera.cx = 319.5;
  m.camera.cy = 239.5;
  for (int f = 0; f < 2; ++f) {
    MapFrame fr;
    fr.name = "gray/" + std::to_string(f) + ".png";
    fr.timestamp_ns = f * 100;
    fr.T_world_cam.translation() = Eigen::Vector3d(0.1 * f, 0, 0);
    fr.descriptors = cv::Mat(3, 8, CV_32F);
    for (int i = 0; i < 3; ++i) {
      fr.keypoints.emplace_back(cv::Point2f(100.f + 10 * i, 200.f + f), 3.f);
      for (int j = 0; j < 8; ++j)
        fr.descriptors.at<float>(i, j) =
            integer_descriptors ? static_cast<float>(i * 8 + j) : 0.25f * (i + j);
    }
    fr.labels = {0, uint64_t{1} << 1, uint64_t{1} << 6};
    fr.landmark = {-1, 0, -1};
    m.frames.push_back(fr);
  }
  Landmark l;
  l.position = {0.05, 0.1, 2.0};
  l.class_id = 1;
  l.vote_share = 1.0f;
  l.observations = {{0, 1}, {1, 1}};
  m.landmarks.push_back(l);
  std::vector<cv::Mat> d{m.frames[0].descriptors, m.frames[1].descriptors};
  VocabularyOptions o;
  o.branching = 2;
  o.depth = 2;
  m.vocabulary = VocabularyTree::train(d, DescriptorType::kFloat, o);
  m.rebuildDatabase();
  return m;
}

TEST(SparseMap, RoundTripExactForIntegerAndRealDescriptors) {
  for (bool integer : {true, false}) {
    const SparseMap m = tinyMap(integer);
    const std::string bytes = serializeMap(m);
    const SparseMap back = parseMap(bytes, "tiny");
    EXPECT_TRUE(serializeMap(back) == bytes);
    for (size_t f = 0; f < m.frames.size(); ++f)
      EXPECT_EQ(cv::norm(m.frames[f].descriptors, back.frames[f].descriptors, cv::NORM_INF), 0.0);
  }
  // Integer-valued float descriptors take one byte per value in the file.
  EXPECT_LT(mapSectionBytes(tinyMap(true)).descriptors,
            mapSectionBytes(tinyMap(false)).descriptors);
}

TEST(SparseMap, ValidateNamesTheProblem) {
  auto expectBad = [](SparseMap m, const std::string& what) {
    try {
      m.validate("x.map");
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("x.map"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  EXPECT_NO_THROW(tinyMap(true).validate("x.map"));
  SparseMap m = tinyMap(true);
  m.frames[0].landmark[0] = 5;
  expectBad(m, "landmark index out of range");
  m = tinyMap(true);
  m.landmarks[0].observations[1].keypoint = 9;
  expectBad(m, "observation keypoint out of range");
  m = tinyMap(true);
  m.landmarks[0].vote_share = 1.5f;
  expectBad(m, "vote share");
  m = tinyMap(true);
  m.landmarks[0].position.x() = std::nan("");
  expectBad(m, "not finite");
  m = tinyMap(true);
  m.frames[1].labels[0] = uint64_t{1} << 40;
  expectBad(m, "unknown class");
  m = tinyMap(true);
  m.frames[1].landmark[2] = 0;  // a second keypoint claiming the landmark
  expectBad(m, "links do not match");
  m = tinyMap(true);
  m.frames[0].keypoints[0].pt.x = 5000;
  expectBad(m, "outside the image");
}

// Class ids beyond 63 (COCO's 80): the label words go into the file as version 2 and come back;
// a map of ids < 64 keeps version 1's layout.
TEST(SparseMap, WideLabelsRoundTripAsVersionTwo) {
  SparseMap m = tinyMap(true);
  const auto version = [](const std::string& bytes) {
    // The envelope's field 2 (version, varint) follows the magic (field 1).
    const size_t at = 2 + static_cast<unsigned char>(bytes[1]);
    EXPECT_EQ(bytes[at], 0x10);
    return static_cast<int>(bytes[at + 1]);
  };
  EXPECT_EQ(version(serializeMap(m)), 1);
  std::vector<SemanticClass> classes = m.classes.classes();
  classes.push_back({"toothbrush", 79, false});
  classes.push_back({"far", 200, true});
  m.classes = ClassSet(classes);
  m.frames[0].labels[2] = LabelSet::of(79) | LabelSet::of(6);
  m.frames[1].labels[0] = LabelSet::of(200);
  const std::string bytes = serializeMap(m);
  EXPECT_EQ(version(bytes), 2);
  const SparseMap back = parseMap(bytes, "wide");
  EXPECT_EQ(back.frames[0].labels[2], LabelSet::of(79) | LabelSet::of(6));
  EXPECT_EQ(back.frames[1].labels[0], LabelSet::of(200));
  EXPECT_EQ(back.frames[0].labels[1], LabelSet::of(1));
  EXPECT_TRUE(serializeMap(back) == bytes);
  // A label of an id the class set lacks is refused as before.
  m.frames[1].labels[1] = LabelSet::of(150);
  EXPECT_THROW(m.validate("m"), InputError);
}

TEST(SparseMap, PruneKeepsStaticKeypointsAndRemapsIndices) {
  const SparseMap m = tinyMap(true);
  const SparseMap s = pruneMap(m, m.classes.staticMask(), "static");
  ASSERT_EQ(s.frames.size(), 2u);
  for (const auto& f : s.frames) {
    ASSERT_EQ(f.size(), 1u);  // only the vent keypoint
    EXPECT_EQ(f.landmark[0], 0);
    EXPECT_EQ(f.labels[0], uint64_t{1} << 1);
  }
  ASSERT_EQ(s.landmarks.size(), 1u);
  EXPECT_EQ(s.landmarks[0].observations, (std::vector<Observation>{{0, 0}, {1, 0}}));
  EXPECT_EQ(s.keep, "static");
  const SparseMap movable = pruneMap(m, m.classes.movableMask(), "movable");
  EXPECT_TRUE(movable.landmarks.empty());
  EXPECT_EQ(movable.frames[0].size(), 1u);
}

}  // namespace
}  // namespace semloc
