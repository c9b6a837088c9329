// Regression tests of the parsers' hardening (issue 19): numbers that used to reach an
// unchecked cast (undefined behaviour for out-of-range values: nlohmann's get<int>() of a float,
// static_cast<int> of a huge double, a double box coordinate cast to float) now give one
// InputError naming the file and the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/features/extractor.h"
#include "semloc/io/hugin_pto.h"
#include "semloc/io/trajectory.h"
#include "semloc/semantic/classes.h"
#include "semloc/semantic/detections.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/json_number.h"
#include "support/input_error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

using test::inputErrorMessage;

#define EXPECT_INPUT_ERROR(call, text)                                      \
  do {                                                                      \
    const std::string what_ = inputErrorMessage([&] { (void)(call); });     \
    EXPECT_NE(what_.find(text), std::string::npos) << "message: " << what_; \
  } while (0)

TEST(ParserHardening, JsonIntRefusesFloatsWideIntegersAndOtherTypes) {
  using nlohmann::json;
  EXPECT_EQ(jsonInt(json(42), "n"), 42);
  EXPECT_EQ(jsonInt(json(7.0), "n"), 7);
  EXPECT_INPUT_ERROR(jsonInt(json(1e20), "n"), "n: 1e+20 outside");
  EXPECT_INPUT_ERROR(jsonInt(json(2.5), "n"), "is not an integer");
  EXPECT_INPUT_ERROR(jsonInt(json(int64_t{1} << 40), "n"), "outside");
  EXPECT_INPUT_ERROR(jsonInt(json(uint64_t{1} << 63), "n"), "outside");
  EXPECT_INPUT_ERROR(jsonInt(json("3"), "n"), "expected an integer, got string");
  EXPECT_INPUT_ERROR(jsonInt(json(64), "id", 0, 63), "id: 64 outside [0, 63]");
  EXPECT_EQ(jsonIntOr(json::object(), "k", 5, "k"), 5);
}

TEST(ParserHardening, CameraWidthMustBeAnIntegerInRange) {
  test::TempDir tmp;
  const fs::path p = tmp / "cam.json";
  const std::string rest = R"(,"height":48,"fx":50,"fy":50,"cx":31.5,"cy":23.5})";
  for (const std::string width : {"1e20", "2.5", "-3", "100000000"}) {
    writeFileAtomic(p, R"({"model":"pinhole","width":)" + width + rest);
    SCOPED_TRACE(width);
    EXPECT_INPUT_ERROR(loadCamera(p), "cam.json: invalid camera: width");
  }
  writeFileAtomic(p, R"({"model":"pinhole","width":64)" + rest);
  EXPECT_EQ(loadCamera(p).width, 64);
}

TEST(ParserHardening, ClassIdsOutOfRangeNameTheEntry) {
  test::TempDir tmp;
  const fs::path p = tmp / "classes.json";
  writeFileAtomic(p, R"([{"name":"vent","id":2147483647},{"name":"bag"}])");  // id + 1 overflowed
  EXPECT_INPUT_ERROR(loadClassSet(p),
                     "classes.json: class entry 0: id: 2147483647 outside [0, 4095]");
  writeFileAtomic(p, R"([{"name":"vent","id":1e30}])");
  EXPECT_INPUT_ERROR(loadClassSet(p), "class entry 0: id");
}

TEST(ParserHardening, DetectionBoxesBeyondAnyImageAreRefused) {
  test::TempDir tmp;
  const fs::path p = tmp / "det.json";
  writeFileAtomic(p, R"({"images":{"a.png":[{"class":"vent","box":[0,0,1e300,5]}]}})");
  EXPECT_INPUT_ERROR(loadDetections(p), "det.json: image 'a.png' entry 0: box coordinate");
  writeFileAtomic(p, R"({"images":{"a.png":[{"class":"vent","box":[-9e6,0,9e6,5]}]}})");
  EXPECT_EQ(loadDetections(p).images.at("a.png").size(), 1u);
}

TEST(ParserHardening, YoloLabelsCheckTheClassIdCoordinatesAndScore) {
  test::TempDir tmp;
  const fs::path p = tmp / "labels.txt";
  const ClassSet classes = ClassSet::defaultIss();
  const cv::Size size(64, 48);
  writeFileAtomic(p, "1e300 0.5 0.5 0.1 0.1\n");
  EXPECT_INPUT_ERROR(readYoloLabels(p, size, classes), "labels.txt:1: unknown class id");
  writeFileAtomic(p, "-1 0.5 0.5 0.1 0.1\n");
  EXPECT_INPUT_ERROR(readYoloLabels(p, size, classes), "unknown class id");
  writeFileAtomic(p, "1 0.5 0.5 0.1 0.1\n0 1e300 0.5 0.1 0.1\n");
  EXPECT_INPUT_ERROR(readYoloLabels(p, size, classes), "labels.txt:2: box coordinate");
  writeFileAtomic(p, "1 0.5 0.5 0.1 0.1 7\n");
  EXPECT_INPUT_ERROR(readYoloLabels(p, size, classes), "score must be in [0, 1]");
  writeFileAtomic(p, "1 0.5 0.5 0.1 0.1 0.5\n");
  EXPECT_EQ(readYoloLabels(p, size, classes).size(), 1u);
}

TEST(ParserHardening, HuginControlPointIndicesAndCoordinatesMustBeSane) {
  test::TempDir tmp;
  const fs::path p = tmp / "p.pto";
  const std::vector<std::string> good{"n0", "N1", "x1", "y2", "X3", "Y4"};
  for (const std::string bad : {"n1e300", "n-1", "n0.5", "xnan", "Yinf"}) {
    std::string line = "c";
    for (const auto& field : good) line += " " + (field[0] == bad[0] ? bad : field);
    writeFileAtomic(p, line + " t0\n");
    SCOPED_TRACE(line);
    EXPECT_INPUT_ERROR(readHuginProject(p), "p.pto:1: bad control point field '" + bad + "'");
  }
  writeFileAtomic(p, "c n0 N1 x1 y2 X3 Y4 t0\n");
  EXPECT_EQ(readHuginProject(p).control_points.size(), 1u);
}

TEST(ParserHardening, TimestampsBeyondInt64NanosecondsAreRefused) {
  EXPECT_INPUT_ERROR(parseTimestamp("1e300"), "timestamp out of range");
  EXPECT_INPUT_ERROR(parseTimestamp("-9.3e9"), "timestamp out of range");
  EXPECT_EQ(parseTimestamp("1500000000.5"), 1500000000500000000);
}

TEST(ParserHardening, ExtractorSettingsRefuseNonIntegerCounts) {
  EXPECT_INPUT_ERROR(ExtractorOptions::fromJson({{"name", "surf"}, {"max_features", 1e20}}),
                     "max_features");
  EXPECT_INPUT_ERROR(ExtractorOptions::fromJson({{"name", "surf"}, {"dynamic_min", "x"}}),
                     "dynamic_min");
}

}  // namespace
}  // namespace semloc
