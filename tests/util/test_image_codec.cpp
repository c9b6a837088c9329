// semloc's own PNG/JPEG codec (util/image_codec) against OpenCV's imgcodecs, which the library
// no longer links: the same pixels for every kind of file semloc reads, and round trips.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "semloc/util/atomic_file.h"
#include "semloc/util/image_codec.h"
#include "semloc/util/resource_paths.h"

namespace semloc {
namespace {

std::string asString(const std::vector<uchar>& v) { return std::string(v.begin(), v.end()); }

std::string cvEncode(const std::string& ext, const cv::Mat& m,
                     const std::vector<int>& params = {}) {
  std::vector<uchar> buf;
  EXPECT_TRUE(cv::imencode(ext, m, buf, params));
  return asString(buf);
}

cv::Mat cvDecode(const std::string& bytes, int flags) {
  const std::vector<uchar> buf(bytes.begin(), bytes.end());
  return cv::imdecode(buf, flags);
}

bool samePixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// A textured image: smooth gradients plus seeded noise, so that JPEG's chroma and PNG's filters
// both have something to do.
cv::Mat texture(int type, uint64_t seed) {
  cv::theRNG().state = seed;
  cv::Mat m(37, 53, type);
  cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(m.depth() == CV_16U ? 65535 : 255));
  cv::Mat noise(m.size(), type);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(20));
  return m + noise;
}

// Both decoders, both flags, on the same bytes.
void expectSameDecoding(const std::string& bytes, const std::string& what) {
  EXPECT_TRUE(
      samePixels(decodeImage(bytes, DecodeColor::kGray), cvDecode(bytes, cv::IMREAD_GRAYSCALE)))
      << what << " gray";
  EXPECT_TRUE(
      samePixels(decodeImage(bytes, DecodeColor::kAny), cvDecode(bytes, cv::IMREAD_ANYCOLOR)))
      << what << " any";
}

TEST(ImageCodec, PngDecodesAsOpenCvDoes) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    const cv::Mat m = texture(type, 7 + type);
    expectSameDecoding(cvEncode(".png", m), "png type " + std::to_string(type));
    expectSameDecoding(encodePng(m), "own png type " + std::to_string(type));
  }
  cv::Mat bilevel = texture(CV_8UC1, 3) > 128;
  expectSameDecoding(cvEncode(".png", bilevel, {cv::IMWRITE_PNG_BILEVEL, 1}), "1-bit png");
}

TEST(ImageCodec, JpegDecodesAsOpenCvDoes) {
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat m = texture(type, 11 + type);
    expectSameDecoding(cvEncode(".jpg", m), "jpeg type " + std::to_string(type));
    expectSameDecoding(cvEncode(".jpg", m, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}), "progressive");
    expectSameDecoding(encodeJpeg(m), "own jpeg type " + std::to_string(type));
  }
}

TEST(ImageCodec, TheShippedIssImagesDecodeAsOpenCvDoes) {
  const std::filesystem::path dir = findData("iss-real");
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".jpg") continue;
    const std::string bytes = readFile(e.path());
    expectSameDecoding(bytes, e.path().string());
    EXPECT_EQ(decodeImage(bytes, DecodeColor::kGray).size(), cv::Size(780, 620));
    ++n;
  }
  EXPECT_EQ(n, 7);
}

TEST(ImageCodec, PngRoundTripIsExact) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1}) {
    const cv::Mat m = texture(type, 5);
    const cv::Mat back = cvDecode(encodePng(m, 9), cv::IMREAD_UNCHANGED);
    EXPECT_TRUE(samePixels(back, m)) << type;
  }
  const cv::Mat m = texture(CV_8UC1, 1);
  const cv::Mat roi = m(cv::Rect(3, 4, 20, 10));  // not continuous
  EXPECT_TRUE(samePixels(decodeImage(encodePng(roi), DecodeColor::kGray), roi));
}

TEST(ImageCodec, JpegEncodesWhatOpenCvReads) {
  // A smooth image, so the loss is small; it is compared with OpenCV's own JPEG at the same
  // quality (the same libjpeg, so about the same error).
  cv::Mat m(60, 80, CV_8UC3);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(3 * x, 4 * y, 2 * (x + y));
  const cv::Mat roi = m(cv::Rect(1, 1, 64, 48));
  const cv::Mat back = cvDecode(encodeJpeg(roi, 90), cv::IMREAD_COLOR);
  const cv::Mat ref =
      cvDecode(cvEncode(".jpg", roi, {cv::IMWRITE_JPEG_QUALITY, 90}), cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), roi.size());
  const double err = cv::norm(back, roi, cv::NORM_L1) / static_cast<double>(roi.total() * 3);
  const double ref_err = cv::norm(ref, roi, cv::NORM_L1) / static_cast<double>(roi.total() * 3);
  EXPECT_LT(err, 3.0);
  EXPECT_LT(err, 1.5 * ref_err + 0.5);
  EXPECT_TRUE(samePixels(cvDecode(encodeJpeg(roi, 90), cv::IMREAD_GRAYSCALE),
                         decodeImage(encodeJpeg(roi, 90), DecodeColor::kGray)));
}

TEST(ImageCodec, BadInputGivesAnEmptyImageAndNoOutput) {
  const std::string png = encodePng(texture(CV_8UC1, 4));
  const std::string jpeg = encodeJpeg(texture(CV_8UC1, 4));
  testing::internal::CaptureStderr();
  EXPECT_TRUE(decodeImage("", DecodeColor::kGray).empty());
  EXPECT_TRUE(decodeImage("GIF89a", DecodeColor::kGray).empty());
  EXPECT_TRUE(decodeImage(png.substr(0, png.size() / 2), DecodeColor::kGray).empty());
  std::string flipped = png;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x55);  // inside IDAT: the CRC fails
  EXPECT_TRUE(decodeImage(flipped, DecodeColor::kAny).empty());
  EXPECT_TRUE(decodeImage(jpeg.substr(0, 20), DecodeColor::kGray).empty());
  // A JPEG cut inside its scan: libjpeg pads it with grey and warns; semloc prints nothing.
  EXPECT_FALSE(decodeImage(jpeg.substr(0, jpeg.size() - 40), DecodeColor::kGray).empty());
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(ImageCodec, UnsupportedEncodingsThrow) {
  EXPECT_THROW(encodePng(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(encodePng(cv::Mat(4, 4, CV_32F, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(encodePng(cv::Mat(4, 4, CV_8UC2, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(encodeJpeg(cv::Mat(4, 4, CV_16U, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(encodeImage(".bmp", cv::Mat(4, 4, CV_8U, cv::Scalar(0))), std::invalid_argument);
  EXPECT_NO_THROW(encodeImage(".JPG", cv::Mat(4, 4, CV_8U, cv::Scalar(0))));
}

}  // namespace
}  // namespace semloc
