// The detector stage without a model: model cards, pre-processing, both decoders, NMS.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "semloc/detection/decoders.h"
#include "semloc/detection/detector.h"
#include "semloc/detection/model_card.h"
#include "semloc/detection/nms.h"
#include "semloc/util/error.h"
#include "support/input_error.h"

namespace semloc {
namespace {

nlohmann::json cardJson(const std::string& decoder, int classes) {
  nlohmann::json names = nlohmann::json::array();
  for (int c = 0; c < classes; ++c) names.push_back(std::string(1, 'c') += std::to_string(c));
  return {{"decoder", decoder},
          {"input", {{"width", 64}, {"height", 32}}},
          {"classes", names},
          {"static", {"c1"}}};
}

TEST(ModelCard, ReadsClassesStaticAndInput) {
  const ModelCard c = modelCardFromJson(cardJson("fastestdet", 3), "m.json");
  EXPECT_EQ(c.classes.size(), 3u);
  EXPECT_TRUE(c.classes.findByName("c1")->is_static);
  EXPECT_FALSE(c.classes.findByName("c0")->is_static);
  EXPECT_EQ(c.input.width, 64);
  EXPECT_EQ(c.attributes(), 8);
}

TEST(ModelCard, DefaultScoreFromTheCard) {
  auto j = cardJson("single-stage-rows", 3);
  EXPECT_FLOAT_EQ(modelCardFromJson(j, "m.json").score, 0.5f);  // absent: 0.5
  j["score"] = 0.3;
  EXPECT_FLOAT_EQ(modelCardFromJson(j, "m.json").score, 0.3f);
  j["score"] = 1.5;
  EXPECT_THROW(modelCardFromJson(j, "m.json"), InputError);
  DetectorOptions o;
  o.model = "m.onnx";
  o.score = 2.0f;
  EXPECT_THROW(o.Check(), OptionError);
}

TEST(ModelCard, ContradictionsNameTheCard) {
  auto j = cardJson("fastestdet", 3);
  j["output"] = {{"shape", {1, 9, 4, 4}}};  // 5 + 3 = 8 attributes, not 9
  try {
    modelCardFromJson(j, "bad_card.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_card.json"), std::string::npos) << e.what();
  }
  auto k = cardJson("yolo9000", 3);
  EXPECT_THROW(modelCardFromJson(k, "c.json"), InputError);
  auto s = cardJson("fastestdet", 3);
  s["static"] = {"sofa"};
  EXPECT_THROW(modelCardFromJson(s, "c.json"), InputError);
}

// Numbers beyond their type's range are refused before any cast (nlohmann's get<int>() and
// get<float>() cast them unchecked: undefined behaviour, and a pad value of inf was accepted).
TEST(ModelCard, OutOfRangeNumbersAreRefusedBeforeTheirCast) {
  auto message = [](const nlohmann::json& j) {
    return test::inputErrorMessage([&] { modelCardFromJson(j, "card.json"); });
  };
  auto width = cardJson("fastestdet", 3);
  width["input"]["width"] = 1e20;
  EXPECT_NE(message(width).find("card.json: input width"), std::string::npos) << message(width);
  auto half = cardJson("fastestdet", 3);
  half["input"]["height"] = 32.5;
  EXPECT_NE(message(half).find("input height"), std::string::npos) << message(half);
  auto pad = cardJson("single-stage-rows", 3);
  pad["input"]["pad_value"] = 1e300;
  EXPECT_NE(message(pad).find("pad_value must be in [0, 255]"), std::string::npos) << message(pad);
  auto shape = cardJson("fastestdet", 3);
  shape["output"] = {{"shape", {1, 1e20, 4, 4}}};
  EXPECT_NE(message(shape).find("output shape"), std::string::npos) << message(shape);
  shape["output"] = {{"shape", 8}};
  EXPECT_NE(message(shape).find("output shape must be an array"), std::string::npos);
  auto ok = cardJson("single-stage-rows", 3);
  ok["input"]["pad_value"] = 0;
  ok["output"] = {{"shape", {1, 100, 8}}};
  EXPECT_EQ(message(ok), "");
}

TEST(ModelCard, ClassSetsBeyondSixtyFourIds) {
  const ModelCard c = modelCardFromJson(cardJson("single-stage-rows", 200), "m.json");
  EXPECT_EQ(c.classes.size(), 200u);
  EXPECT_EQ(c.classes.allMask().count(), 200);
}

TEST(Nms, PerClassAndAgnostic) {
  std::vector<Detection> d = {{0, 0.9f, {0, 0, 10, 10}},
                              {0, 0.8f, {1, 1, 10, 10}},   // overlaps the first, same class
                              {1, 0.85f, {1, 0, 10, 10}},  // overlaps, other class
                              {0, 0.7f, {50, 50, 10, 10}}};
  const auto per_class = nonMaximumSuppression(d, 0.45);
  ASSERT_EQ(per_class.size(), 3u);
  EXPECT_FLOAT_EQ(per_class[0].score, 0.9f);
  EXPECT_EQ(per_class[1].class_id, 1);
  const auto agnostic = nonMaximumSuppression(d, 0.45, true);
  ASSERT_EQ(agnostic.size(), 2u);
  EXPECT_FLOAT_EQ(agnostic[1].score, 0.7f);
  EXPECT_NEAR(boxIou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0, 1e-9);
}

TEST(Preprocess, LetterboxMapsBoxesBack) {
  InputSpec s;
  s.width = s.height = 100;
  s.letterbox = true;
  const cv::Mat img(50, 200, CV_8UC1, cv::Scalar(200));
  const PreparedInput p = prepareInput(img, s);
  ASSERT_EQ(p.blob.size[1], 3);
  EXPECT_EQ(p.blob.size[2], 100);
  EXPECT_DOUBLE_EQ(p.transform.scale_x, 0.5);
  EXPECT_DOUBLE_EQ(p.transform.offset_y, 37);  // (100 - 25) / 2
  // The padded rows hold the pad value, the image rows the image.
  EXPECT_NEAR(p.blob.ptr<float>(0, 0)[0], 114 / 255.0, 1e-6);
  EXPECT_NEAR(p.blob.ptr<float>(0, 0)[50 * 100 + 50], 200 / 255.0, 1e-6);
  const cv::Rect2f b = p.transform.toImage(10, 37, 60, 62);
  EXPECT_NEAR(b.x, 20, 1e-4);
  EXPECT_NEAR(b.y, 0, 1e-4);
  EXPECT_NEAR(b.width, 100, 1e-4);
  EXPECT_NEAR(b.height, 50, 1e-4);
}

TEST(Decoders, FastestDetCell) {
  const ModelCard card = modelCardFromJson(cardJson("fastestdet", 2), "m.json");
  const int sz[] = {1, 7, 2, 2};
  cv::Mat blob(4, sz, CV_32F, cv::Scalar(0));
  auto at = [&](int ch, int y, int x) -> float& { return blob.ptr<float>(0, ch)[y * 2 + x]; };
  at(0, 1, 0) = 0.9f;  // objectness of cell (x 0, y 1)
  at(1, 1, 0) = 0.0f;  // tanh(0) = 0: centre at the cell corner
  at(2, 1, 0) = 0.0f;
  at(3, 1, 0) = 0.0f;  // sigmoid(0) = 0.5 of the image
  at(4, 1, 0) = 0.0f;
  at(6, 1, 0) = 0.8f;  // class 1
  at(5, 1, 0) = 0.1f;
  InputTransform t;
  t.scale_x = 64.0 / 640;
  t.scale_y = 32.0 / 480;
  t.image = {640, 480};
  const auto d = decodeFastestDet(blob, card, t, 0.5f);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].class_id, 1);
  EXPECT_NEAR(d[0].score, std::pow(0.9, 0.6) * std::pow(0.8, 0.4), 1e-5);
  // Centre (0, 0.5) of the image, size 0.5 x 0.5, clipped at x = 0.
  EXPECT_NEAR(d[0].box.x, 0, 1e-3);
  EXPECT_NEAR(d[0].box.width, 160, 1e-3);
  EXPECT_NEAR(d[0].box.y, 120, 1e-3);
  EXPECT_NEAR(d[0].box.height, 240, 1e-3);
}

TEST(Decoders, SingleStageRowsBothLayouts) {
  auto j = cardJson("single-stage-rows", 3);
  for (const bool transposed : {false, true}) {
    j["output"] = {{"objectness", true}, {"transposed", transposed}};
    const ModelCard card = modelCardFromJson(j, "m.json");
    const int rows = 4, a = 8;
    const int sz_rows[] = {1, rows, a}, sz_t[] = {1, a, rows};
    cv::Mat blob(3, transposed ? sz_t : sz_rows, CV_32F, cv::Scalar(0));
    auto set = [&](int r, int k, float v) {
      blob.ptr<float>()[transposed ? k * rows + r : r * a + k] = v;
    };
    const float row2[] = {32, 16, 20, 10, 0.9f, 0.1f, 0.2f, 0.7f};
    for (int k = 0; k < a; ++k) set(2, k, row2[k]);
    set(3, 4, 0.3f);  // below the score
    set(3, 5, 0.3f);
    InputTransform t;
    t.image = {64, 32};
    const auto d = decodeSingleStageRows(blob, card, t, 0.25f);
    ASSERT_EQ(d.size(), 1u) << transposed;
    EXPECT_EQ(d[0].class_id, 2);
    EXPECT_NEAR(d[0].score, 0.63, 1e-5);
    EXPECT_NEAR(d[0].box.x, 22, 1e-4);
    EXPECT_NEAR(d[0].box.y, 11, 1e-4);
    EXPECT_NEAR(d[0].box.width, 20, 1e-4);
    // A blob of the other layout contradicts the card.
    cv::Mat wrong(3, transposed ? sz_rows : sz_t, CV_32F, cv::Scalar(0));
    EXPECT_THROW(decodeOutput(wrong, card, t, 0.25f), InputError);
  }
}

}  // namespace
}  // namespace semloc
