// XFeat's decoding (heat map, peaks, descriptor sampling) and the model search, without the model.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "semloc/features/model_path.h"
#include "semloc/features/xfeat/xfeat_decode.h"
#include "semloc/features/xfeat/xfeat_extractor.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

using namespace xfeat;

// A network output with flat logits (the dustbin wins everywhere) and peaks where asked.
NetworkOutput flatOutput() {
  NetworkOutput o;
  const int cells = kGridWidth * kGridHeight;
  o.logits = cv::Mat(kCell * kCell + 1, cells, CV_32F, cv::Scalar(0));
  o.logits.row(kCell * kCell).setTo(10.f);  // dustbin
  o.reliability = cv::Mat(1, cells, CV_32F, cv::Scalar(1));
  o.descriptors = cv::Mat(kDescriptorSize, cells, CV_32F, cv::Scalar(0));
  for (int c = 0; c < cells; ++c) o.descriptors.at<float>(c % kDescriptorSize, c) = 2.f;
  return o;
}

void addPeak(NetworkOutput& o, int x, int y, float logit) {
  const int cell = (y / kCell) * kGridWidth + x / kCell;
  o.logits.at<float>((y % kCell) * kCell + x % kCell, cell) = logit;
}

TEST(XFeatDecode, HeatmapIsThePixelShuffledSoftmax) {
  NetworkOutput o = flatOutput();
  addPeak(o, 123, 45, 20.f);
  const cv::Mat heat = keypointHeatmap(o);
  ASSERT_EQ(heat.size(), cv::Size(kInputWidth, kInputHeight));
  cv::Point at;
  double max = 0;
  cv::minMaxLoc(heat, nullptr, &max, nullptr, &at);
  EXPECT_EQ(at, cv::Point(123, 45));
  // softmax: e^20 / (e^20 + e^10 + 63) within its cell.
  EXPECT_NEAR(max, 1.0 / (1.0 + std::exp(-10.0) + 63 * std::exp(-20.0)), 1e-5);
  // Every cell's 64 probabilities and its dustbin sum to one.
  EXPECT_NEAR(cv::sum(heat)[0],
              max + (kGridWidth * kGridHeight - 1) * 64 / (64 + std::exp(10.0)) +
                  63 / (std::exp(20.0) + std::exp(10.0) + 63),
              1e-2);
}

TEST(XFeatDecode, PeaksAreLocalMaximaInsideTheValidArea) {
  NetworkOutput o = flatOutput();
  addPeak(o, 103, 100, 20.f);
  addPeak(o, 105, 101, 15.f);  // inside the first one's 5x5 window (next cell): suppressed
  addPeak(o, 300, 200, 18.f);
  addPeak(o, 600, 400, 19.f);
  cv::Mat valid(kInputHeight, kInputWidth, CV_8UC1, cv::Scalar(255));
  valid(cv::Rect(550, 350, 90, 130)).setTo(0);  // masks the third
  const auto kps = detectKeypoints(o, valid, {});
  ASSERT_EQ(kps.size(), 2u);
  EXPECT_EQ(kps[0].pt, cv::Point2f(103, 100));  // best first
  EXPECT_EQ(kps[1].pt, cv::Point2f(300, 200));
  DecodeOptions one;
  one.top_k = 1;
  EXPECT_EQ(detectKeypoints(o, cv::Mat(), one).size(), 1u);
  EXPECT_EQ(detectKeypoints(o, cv::Mat(), {}).size(), 3u);
}

TEST(XFeatDecode, DescriptorsAreUnitLengthBilinearSamples) {
  const NetworkOutput o = flatOutput();
  // At a cell centre (u, v integer) the sample is that cell's normalised vector.
  const float x = (10 + 0.5f) * (kInputWidth - 1) / kGridWidth,
              y = (3 + 0.5f) * (kInputHeight - 1) / kGridHeight;
  const cv::Mat d = sampleDescriptors(o, {{x, y}, {5.f, 7.f}, {333.3f, 222.2f}});
  ASSERT_EQ(d.rows, 3);
  ASSERT_EQ(d.cols, kDescriptorSize);
  for (int i = 0; i < d.rows; ++i) EXPECT_NEAR(cv::norm(d.row(i)), 1.0, 1e-5);
  const int cell = 3 * kGridWidth + 10;
  EXPECT_NEAR(d.at<float>(0, cell % kDescriptorSize), 1.0f, 1e-4);
}

TEST(XFeatDecode, FitKeepsTheAspectAndMarksThePadding) {
  const cv::Mat gray(620, 780, CV_8UC1, cv::Scalar(100));
  cv::Mat mask(gray.size(), CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 0, 390, 620)).setTo(255);
  const NetworkFrame f = fitToNetwork(gray, mask, true);
  EXPECT_NEAR(f.scale, 480.0 / 620, 1e-9);
  const int w = static_cast<int>(std::lround(780 * f.scale));
  EXPECT_EQ(f.valid.at<uchar>(10, 10), 255);
  EXPECT_EQ(f.valid.at<uchar>(10, w - 5), 0);  // outside the mask
  EXPECT_EQ(f.valid.at<uchar>(10, w + 5), 0);  // padding
  EXPECT_EQ(f.input.at<uchar>(10, 10), 100);
  EXPECT_EQ(f.input.at<uchar>(10, w - 5), 0);  // masked input
}

TEST(ModelPath, ExplicitThenEnvironmentThenRelativePlaces) {
  const test::TempDir dir;
  const std::string name = "semloc_test_model.onnx";
  EXPECT_THROW(findModel(name, (dir / "missing.onnx").string()), InputError);
  try {
    findModel(name, (dir / "missing.onnx").string());
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.onnx"), std::string::npos) << e.what();
  }
  std::ofstream(dir / name) << "x";
  ::setenv("SEMLOC_MODELS", dir.path().c_str(), 1);
  EXPECT_EQ(findModel(name), dir / name);
  EXPECT_TRUE(modelAvailable(name));
  const auto places = modelSearchPaths(name);
  ASSERT_GE(places.size(), 2u);
  EXPECT_EQ(places[0], dir / name);  // then beside the executable (share/semloc/models)
  EXPECT_EQ(places[1].parent_path().filename(), "models");
  ::unsetenv("SEMLOC_MODELS");
  EXPECT_FALSE(modelAvailable(name));
  try {
    findModel(name);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("SEMLOC_MODELS"), std::string::npos) << e.what();
  }
}

TEST(XFeatOptions, ChecksAndDefaults) {
  ExtractorOptions o = ExtractorOptions::xfeat();
  EXPECT_NO_THROW(o.Check());
  EXPECT_TRUE(o.learned());
  EXPECT_EQ(XFeatExtractor::xfeatOptions(o).decode.top_k, 4096);
  o.masked_input = true;
  EXPECT_EQ(XFeatExtractor::xfeatOptions(o).decode.top_k, 1024);
  o.max_features = 500;
  EXPECT_EQ(XFeatExtractor::xfeatOptions(o).decode.top_k, 500);
  ExtractorOptions s;
  s.name = "surf";
  s.masked_input = true;
  EXPECT_THROW(s.Check(), OptionError);
  const ExtractorOptions back = ExtractorOptions::fromJson(o.toJson());
  EXPECT_TRUE(back.masked_input);
  EXPECT_EQ(back.name, "xfeat");
}

}  // namespace
}  // namespace semloc
