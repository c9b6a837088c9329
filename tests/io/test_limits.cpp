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

// Found by fuzzing (fuzz/corpus/image_header/jpeg-stray-bytes-before-sof): a JPEG whose markers
// semloc's header walker gives up on (stray bytes after a table), which libjpeg still reads,
// skipping them; its start of frame says 140 x 64015. With the height raised to 1420 it is 91 Mpx:
// the decoder's own reading of the header refuses it before decoding, with the same message.
TEST(Limits, AJpegWithStrayBytesBeforeItsFrameIsStillRefusedBeforeDecoding) {
  std::string jpeg(
      "\xff\xd8\xff\xe0\x00\x10\x0a\x46\x49\x46\x00\x01\x01\x00\x00\x01"
      "\x00\x01\x00\x00\xff\xdb\x00\x43\x00\x0a\x01\x01\x01\x01\xff\xff"
      "\xff\xff\xff\xff\xff\x38\x02\x02\x04\x01\x01\x00\x00\x01\x00\x01"
      "\x00\x00\xff\xdb\x00\x43\x00\x02\x01\x01\x01\x01\xff\x03\x02\x02"
      "\x02\x02\x05\x04\x04\x03\x04\x06\x05\x06\x06\x05\x06\x06\x06\x07"
      "\x09\x08\x06\x07\x09\x04\x06\x06\x08\x0b\x08\x09\x0a\x0a\x0a\x0a"
      "\x0a\x06\x08\x0b\x0c\xf3\x0a\x0c\x09\x0a\x0a\x0a\x5d\xff\xc0\x00"
      "\x0b\x08\x00\x8c\xfa\x0f\x01\x01\x11\x00\x05\x05\x02\x36\xfa\xff"
      "\xda\x00\x08\x01\x01\x00\x00\x06\xe8\xd1\x53\xff\xd4",
      141);
  ASSERT_EQ(jpeg.substr(0x6d, 2), "\xff\xc0");
  EXPECT_FALSE(encodedImageSize(jpeg).has_value());  // the walker gives up
  jpeg[0x72] = 0x05;                                 // height 0x008c -> 0x058c (1420 rows)
  test::TempDir tmp;
  const fs::path path = tmp / "stray.jpg";
  writeFileAtomic(path, jpeg);
  const std::string what = inputErrorMessage([&] { loadGray(path); });
  EXPECT_NE(what.find("stray.jpg: 64015x1420 image, more than the largest"), std::string::npos)
      << what;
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
