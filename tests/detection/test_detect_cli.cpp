// `semloc detect` end to end on FastestDet (../shared/models): against an independent
// python3-opencv + numpy decoding, the 80 COCO classes through relpose, and the bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "semloc/detection/nms.h"
#include "semloc/semantic/detections.h"
#include "semloc/util/atomic_file.h"
#include "support/cli.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;
using test::runCli;
using test::runCommand;

fs::path modelsDir() { return test::sharedDir() / "models"; }
fs::path fastestDet() { return modelsDir() / "fastestdet_coco_352.onnx"; }
fs::path sampleImage() { return modelsDir() / "fastestdet_sample.jpg"; }
fs::path card() { return test::sourceRoot() / "models" / "fastestdet_coco_352.json"; }

#define SEMLOC_REQUIRE_FASTESTDET()                                                \
  do {                                                                             \
    if (!fs::exists(fastestDet()) || !fs::exists(sampleImage()))                   \
      GTEST_SKIP() << "FastestDet not found at " << fastestDet() << "; skipping";  \
    if (!fs::exists(card())) GTEST_SKIP() << "model card not found at " << card(); \
  } while (0)

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) out.push_back(cell);
  return out;
}

// The path in single quotes (built by append: GCC 12 warns falsely on "'" + string).
std::string q(const fs::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

class DetectCli : public ::testing::Test {
 protected:
  std::string detect(const fs::path& images, const fs::path& out, const std::string& extra = "") {
    return "detect --model " + q(fastestDet()) + " --card " + q(card()) + " --images " + q(images) +
           " --out " + q(out) + " " + extra;
  }
  fs::path listOf(const std::vector<fs::path>& images) {
    const fs::path list = tmp / "images.txt";
    std::ofstream o(list);
    for (const auto& p : images) o << p.string() << "\n";
    return list;
  }
  test::TempDir tmp;
};

TEST_F(DetectCli, FastestDetMatchesPythonReference) {
  SEMLOC_REQUIRE_FASTESTDET();
  const fs::path script = test::sourceRoot() / "tests" / "detection" / "fastestdet_reference.py";
  if (runCommand("/usr/bin/python3 -c 'import cv2, numpy' 2>&1").code != 0)
    GTEST_SKIP() << "/usr/bin/python3 lacks cv2/numpy (Debian python3-opencv, python3-numpy)";
  const fs::path out = tmp / "det.json";
  const auto r = runCli(detect(listOf({sampleImage()}), out, "--score 0.65 --class-agnostic"));
  ASSERT_EQ(r.code, 0) << r.output;
  const DetectionSet ours = loadDetections(out);
  ASSERT_EQ(ours.classes.size(), 80u);
  const std::vector<Detection>& mine = ours.find(sampleImage().string());
  const auto py = runCommand("/usr/bin/python3 " + q(script) + " " + q(fastestDet()) + " " +
                             q(sampleImage()) + " 0.65 0.45");
  ASSERT_EQ(py.code, 0) << py.output;
  const auto ref = nlohmann::json::parse(py.output);
  ASSERT_FALSE(ref.empty()) << "the reference found nothing on the sample";
  ASSERT_EQ(mine.size(), ref.size()) << r.output << py.output;
  for (const auto& e : ref) {
    const auto b = e["box"].get<std::vector<double>>();
    const cv::Rect2f rb(b[0], b[1], b[2] - b[0], b[3] - b[1]);
    double best = 0;
    for (const Detection& d : mine)
      if (d.class_id == e["class"].get<int>()) best = std::max(best, boxIou(d.box, rb));
    EXPECT_GT(best, 0.9) << e.dump();
  }
}

TEST_F(DetectCli, CocoClassesThroughRelposePost) {
  SEMLOC_REQUIRE_FASTESTDET();
  // Two views: the sample and the sample shifted by 12 px.
  const cv::Mat a = cv::imread(sampleImage().string(), cv::IMREAD_COLOR);
  cv::Mat b;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 12, 0, 1, 5);
  cv::warpAffine(a, b, shift, a.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  fs::create_directories(tmp / "images");
  cv::imwrite((tmp / "images" / "a.png").string(), a);
  cv::imwrite((tmp / "images" / "b.png").string(), b);
  const fs::path det = tmp / "det.json";
  const auto r = runCli(detect(tmp / "images", det, "--score 0.3 --threads 2"));
  ASSERT_EQ(r.code, 0) << r.output;
  DetectionSet set = loadDetections(det);
  ASSERT_FALSE(set.find("a.png").empty());
  // A box of a class with an id beyond 63 on both views (the 64-bit mask refused these).
  const int toothbrush = set.classes.findByName("toothbrush")->id;
  ASSERT_EQ(toothbrush, 79);
  for (auto& [key, dets] : set.images) dets.push_back({toothbrush, 0.9f, {0, 0, 500, 335}});
  saveDetections(det, set);
  const auto rp = runCli("relpose --images " + q(tmp / "images") +
                         " --pair a.png b.png --mode post --all-classes --detections " + q(det) +
                         " --out " + q(tmp / "rp"));
  ASSERT_EQ(rp.code, 0) << rp.output;
  std::ifstream csv(tmp / "rp" / "pairs.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  const std::vector<std::string> h = splitCsv(header), v = splitCsv(row);
  const auto it = std::find(h.begin(), h.end(), "matches");
  ASSERT_NE(it, h.end()) << header;
  // Every keypoint carries "toothbrush", so post keeps class-consistent matches.
  EXPECT_GT(std::stoi(v.at(it - h.begin())), 20) << row;
}

// Each bad input: exit 2, one message naming the file, no output.
TEST_F(DetectCli, BadInputsFailCleanly) {
  SEMLOC_REQUIRE_FASTESTDET();
  const fs::path out = tmp / "det.json";
  const fs::path images = listOf({sampleImage()});
  auto expectFails = [&](const std::string& args, const std::string& names) {
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(names), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  };
  // Corrupt model.
  writeFileAtomic(tmp / "corrupt.onnx", "this is not a protobuf");
  expectFails("detect --model " + q(tmp / "corrupt.onnx") + " --card " + q(card()) + " --images " +
                  q(images) + " --out " + q(out),
              "corrupt.onnx: cannot load the ONNX model");
  // A model of another layout (XFeat) under FastestDet's card.
  const fs::path xfeat = modelsDir() / "xfeat_640x480.onnx";
  if (fs::exists(xfeat))
    expectFails("detect --model " + q(xfeat) + " --card " + q(card()) + " --images " + q(images) +
                    " --out " + q(out),
                "xfeat_640x480.onnx: ");
  // An image that is not an image.
  writeFileAtomic(tmp / "notimage.jpg", "plain text");
  expectFails(detect(listOf({sampleImage(), tmp / "notimage.jpg"}), out),
              "notimage.jpg: not a readable image");
  // A card that contradicts the model: 79 class names for 80 class channels.
  auto j = nlohmann::json::parse(readFile(card()));
  j["classes"].erase(j["classes"].size() - 1);
  j.erase("output");
  writeFileAtomic(tmp / "short.json", j.dump());
  expectFails("detect --model " + q(fastestDet()) + " --card " + q(tmp / "short.json") +
                  " --images " + q(images) + " --out " + q(out),
              "short.json");
}

}  // namespace
}  // namespace semloc
