#include <gtest/gtest.h>

#include <fstream>

#include "semloc/semantic/detections.h"
#include "semloc/semantic/labels.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

std::string errorOf(const std::filesystem::path& p) {
  try {
    loadDetections(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Classes, DefaultIssSet) {
  const ClassSet c = ClassSet::defaultIss();
  ASSERT_EQ(c.size(), 8u);
  for (const char* s : {"handrail", "vent", "light", "hatch", "dock", "sign"})
    EXPECT_TRUE(c.findByName(s)->is_static) << s;
  for (const char* s : {"cargo_bag", "laptop"}) EXPECT_FALSE(c.findByName(s)->is_static) << s;
  EXPECT_EQ(c.staticMask(), 0b00111111u);
  EXPECT_EQ(c.movableMask(), 0b11000000u);
}

TEST(Classes, UserSetFromJsonAndErrors) {
  test::TempDir tmp;
  std::ofstream(tmp / "c.json") << R"({"classes": [{"name": "pipe", "id": 3, "static": true},
                                                   {"name": "cup", "static": false}]})";
  const ClassSet c = loadClassSet(tmp / "c.json");
  EXPECT_EQ(c.findByName("cup")->id, 4);
  EXPECT_EQ(c.staticMask(), 1u << 3);
  std::ofstream(tmp / "dup.json") << R"([{"name": "a", "id": 1}, {"name": "a", "id": 2}])";
  EXPECT_THROW(loadClassSet(tmp / "dup.json"), InputError);
  // Ids beyond 63 are fine (LabelSet has no size limit), beyond kMaxClassId they are not.
  std::ofstream(tmp / "big.json") << R"([{"name": "a", "id": 5000}])";
  EXPECT_THROW(loadClassSet(tmp / "big.json"), InputError);
}

TEST(Detections, RoundTripAndLookupByBareName) {
  test::TempDir tmp;
  DetectionSet d;
  d.meta = {{"detector", "test"}};
  d.images["gray/1.png"] = {{1, 0.9f, cv::Rect2f(10, 20, 30, 40)}, {6, 0.5f, {0, 0, 5, 5}}};
  saveDetections(tmp / "det.json", d);
  const DetectionSet r = loadDetections(tmp / "det.json");
  ASSERT_EQ(r.find("gray/1.png").size(), 2u);
  EXPECT_EQ(r.find("1.png").size(), 2u);
  EXPECT_EQ(r.find("gray/1.png")[0].class_id, 1);
  EXPECT_FLOAT_EQ(r.find("gray/1.png")[0].box.width, 30.f);
  EXPECT_EQ(r.meta["detector"], "test");
  EXPECT_TRUE(r.find("other.png").empty());
}

TEST(Detections, InvalidEntriesNameImageAndEntry) {
  test::TempDir tmp;
  std::ofstream(tmp / "unknown.json")
      << R"({"images": {"a.png": [{"class": "vent", "box": [0,0,1,1]}, {"class": "bagel", "box": [0,0,1,1]}]}})";
  const std::string e1 = errorOf(tmp / "unknown.json");
  EXPECT_NE(e1.find("unknown class 'bagel'"), std::string::npos) << e1;
  EXPECT_NE(e1.find("'a.png' entry 1"), std::string::npos) << e1;
  std::ofstream(tmp / "empty.json")
      << R"({"images": {"a.png": [{"class": "vent", "box": [5,5,5,9]}]}})";
  EXPECT_NE(errorOf(tmp / "empty.json").find("empty box"), std::string::npos);
  std::ofstream(tmp / "nan.json")
      << R"({"images": {"a.png": [{"class": "vent", "box": [0,0,NaN,1]}]}})";
  EXPECT_NE(errorOf(tmp / "nan.json").find("invalid JSON"), std::string::npos);
  std::ofstream(tmp / "null.json")
      << R"({"images": {"a.png": [{"class": "vent", "box": [0,0,null,1]}]}})";
  EXPECT_FALSE(errorOf(tmp / "null.json").empty());
  std::ofstream(tmp / "corrupt.json") << R"({"images": {"a.png": [{"class": "ve)";
  EXPECT_NE(errorOf(tmp / "corrupt.json").find("corrupt.json: invalid JSON"), std::string::npos);
  EXPECT_NE(errorOf(tmp / "missing.json").find("no such file"), std::string::npos);
}

TEST(Detections, ClippingAndWhollyOutside) {
  const std::vector<Detection> d = {{0, 1.f, cv::Rect2f(-10, -10, 30, 30)}};
  const auto c = clipDetections(d, {100, 50}, "x.png");
  EXPECT_FLOAT_EQ(c[0].box.x, 0.f);
  EXPECT_FLOAT_EQ(c[0].box.width, 20.f);
  const std::vector<Detection> out = {{0, 1.f, cv::Rect2f(200, 10, 30, 30)}};
  try {
    clipDetections(out, {100, 50}, "x.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'x.png' detection 0"), std::string::npos);
  }
}

TEST(Detections, YoloLabels) {
  test::TempDir tmp;
  std::ofstream(tmp / "a.txt") << "1 0.5 0.5 0.2 0.4\n7 0.1 0.1 0.1 0.1 0.8\n";
  const auto d = readYoloLabels(tmp / "a.txt", {200, 100}, ClassSet::defaultIss());
  ASSERT_EQ(d.size(), 2u);
  EXPECT_FLOAT_EQ(d[0].box.x, 80.f);
  EXPECT_FLOAT_EQ(d[0].box.y, 30.f);
  EXPECT_FLOAT_EQ(d[0].box.width, 40.f);
  EXPECT_FLOAT_EQ(d[1].score, 0.8f);
  std::ofstream(tmp / "b.txt") << "12 0.5 0.5 0.2 0.4\n";
  EXPECT_THROW(readYoloLabels(tmp / "b.txt", {200, 100}, ClassSet::defaultIss()), InputError);
}

TEST(Labels, OverlappingBoxesGiveSeveralLabelsAndMasks) {
  const std::vector<Detection> d = {{1, 1.f, cv::Rect2f(0, 0, 10, 10)},
                                    {2, 1.f, cv::Rect2f(5, 5, 10, 10)},
                                    {6, 1.f, cv::Rect2f(30, 30, 5, 5)}};
  EXPECT_EQ(labelsAt({7, 7}, d), (1u << 1) | (1u << 2));
  EXPECT_EQ(labelsAt({2, 2}, d), 1u << 1);
  EXPECT_EQ(labelsAt({20, 20}, d), 0u);
  EXPECT_EQ(labelsAt({32, 32}, d, ClassSet::defaultIss().staticMask()), 0u);
  const cv::Mat m = maskFromDetections(d, {40, 40}, ClassSet::defaultIss().staticMask());
  EXPECT_EQ(m.at<uchar>(7, 7), 255);
  EXPECT_EQ(m.at<uchar>(32, 32), 0);
  EXPECT_EQ(cv::countNonZero(m), 11 * 11 * 2 - 6 * 6);
  EXPECT_EQ(cv::countNonZero(maskForClass(d, {40, 40}, 6)), 36);
}

}  // namespace
}  // namespace semloc
