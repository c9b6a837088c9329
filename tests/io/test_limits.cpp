// Limits stated and enforced (the largest file, image and map semloc accepts) and empty inputs
// (a sequence without frames, an estimate without poses).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "semloc/io/dataset.h"
#include "semloc/io/image.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/cli.h"
#include "support/input_error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

namespace fs = std::filesystem;

using test::inputErrorMessage;

// A PNG signature and IHDR chunk for a width x height image (no pixel data).
std::string pngHeader(uint32_t width, uint32_t height) {
  std::string b("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  for (uint32_t v : {width, height})
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<char>((v >> s) & 0xFF));
  b += std::string("\x08\x00\x00\x00\x00", 5);
  return b;
}

TEST(Limits, AFileLargerThanOneGibIsRefusedBeforeReading) {
  test::TempDir tmp;
  const fs::path big = tmp / "big.map";
  { std::ofstream(big).put('x'); }
  fs::resize_file(big, (uintmax_t{1} << 30) + 1);  // 1 GiB + 1 byte, sparse: no disk used
  const std::string what = inputErrorMessage([&] { readFile(big); });
  EXPECT_NE(what.find("big.map"), std::string::npos) << what;
  EXPECT_NE(what.find("1 GiB"), std::string::npos) << what;
  const auto r = test::runCli("map info " + big.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("more than the largest file"), std::string::npos) << r.output;
}

TEST(Limits, ImageSizeReadFromPngAndJpegHeaders) {
  cv::Mat image(37, 53, CV_8U, cv::Scalar(90));
  for (const std::string ext : {".png", ".jpg"}) {
    std::vector<uchar> buf;
    ASSERT_TRUE(cv::imencode(ext, image, buf));
    const auto size =
        encodedImageSize(std::string_view(reinterpret_cast<char*>(buf.data()), buf.size()));
    ASSERT_TRUE(size.has_value()) << ext;
    EXPECT_EQ(*size, cv::Size(53, 37)) << ext;
    // Truncated headers give no size (the decoder then refuses the file).
    EXPECT_FALSE(encodedImageSize(std::string_view(reinterpret_cast<char*>(buf.data()), 10)));
  }
  EXPECT_FALSE(encodedImageSize("P5\n3 2\n255\n"));
}

TEST(Limits, AnImageBeyondTheLimitIsRefusedBeforeDecoding) {
  test::TempDir tmp;
  const fs::path png = tmp / "huge.png";
  writeFileAtomic(png, pngHeader(20000, 20000));  // 400 Mpx, no pixel data
  const std::string what = inputErrorMessage([&] { loadGray(png); });
  EXPECT_NE(what.find("huge.png: 20000x20000 image, more than the largest"), std::string::npos)
      << what;
  writeFileAtomic(png, pngHeader(8192, 8192));  // at the limit: the decoder decides (corrupt)
  EXPECT_NE(inputErrorMessage([&] { loadGray(png); }).find("not a readable image"),
            std::string::npos);
}

TEST(Limits, ASequenceWithoutFramesIsRefused) {
  test::TempDir tmp;
  writeFileAtomic(tmp / "seq" / "gray.txt", "# timestamp filename\n");
  const std::string what = inputErrorMessage([&] { readSequence(tmp / "seq"); });
  EXPECT_NE(what.find("gray.txt: no images listed"), std::string::npos) << what;
}

TEST(Limits, EvalOfAnEstimateWithoutPosesSaysNothingWasLocalized) {
  test::TempDir tmp;
  writeFileAtomic(tmp / "gt.txt", "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n3 2 0 0 0 0 0 1\n");
  writeFileAtomic(tmp / "empty.txt", "# timestamp tx ty tz qx qy qz qw\n");
  writeFileAtomic(tmp / "elsewhen.txt", "9000000000000000000 0 0 0 0 0 0 1\n");
  for (const std::string align : {"none", "se3", "sim3"}) {
    const auto r =
        test::runCli("eval --estimate " + (tmp / "empty.txt").string() + " --groundtruth " +
                     (tmp / "gt.txt").string() + " --align " + align);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("nothing was localized: the estimate has no poses"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("success rate: 0 of 3 frames"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("APE"), std::string::npos) << r.output;
  }
  const auto r = test::runCli("eval --estimate " + (tmp / "elsewhen.txt").string() +
                              " --groundtruth " + (tmp / "gt.txt").string());
  EXPECT_NE(r.output.find("no estimated pose lies at a ground-truth time"), std::string::npos)
      << r.output;
  const auto e = test::runCli("eval --estimate " + (tmp / "gt.txt").string() + " --groundtruth " +
                              (tmp / "empty.txt").string());
  EXPECT_EQ(e.code, 2) << e.output;
  EXPECT_NE(e.output.find("empty.txt: no poses"), std::string::npos) << e.output;
}

}  // namespace
}  // namespace semloc
