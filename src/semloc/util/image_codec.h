#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

namespace semloc {

// PNG and JPEG in memory, through libpng and libjpeg (Debian's libjpeg62-turbo) directly rather
// than OpenCV's image codecs, whose Debian build links GDAL, GDCM, Poppler and about 80 other
// libraries into every process (25 MB resident; docs/RESULTS.md, "Issue 13: memory"). The
// decoded pixels equal cv::imdecode's for the same flags (tests/util/test_image_codec.cpp).
// Nothing here prints: the libraries' warnings are dropped, their errors become a failed result.

enum class DecodeColor {
  kGray,  // 8-bit, one channel (cv::IMREAD_GRAYSCALE)
  kAny,   // 8-bit, one channel for gray images, else three in BGR order (cv::IMREAD_ANYCOLOR)
};

// Beyond this many pixels decodeImage refuses by default, as OpenCV's decoders do.
inline constexpr int64_t kMaxDecodePixels = int64_t{1} << 30;

// Decodes a PNG (any bit depth, palette, alpha dropped) or a baseline/progressive JPEG (gray or
// YCbCr). Returns an empty Mat when the bytes are neither, or are corrupt. 16-bit samples are
// reduced to their high byte; EXIF orientation is not applied (images are used as stored).
// An image of more than max_pixels by the decoder's own reading of its header is not decoded
// (nothing is allocated for it): the result is empty and *refused, when given, its size.
cv::Mat decodeImage(std::string_view bytes, DecodeColor color,
                    int64_t max_pixels = kMaxDecodePixels, cv::Size* refused = nullptr);

// PNG of an 8- or 16-bit image with 1, 3 (BGR) or 4 (BGRA) channels; zlib `compression` 0-9.
// Throws std::invalid_argument for another type or an empty image.
std::string encodePng(const cv::Mat& image, int compression = 1);

// Baseline JPEG of an 8-bit image with 1 or 3 (BGR) channels at `quality` 1-100.
// Throws std::invalid_argument for another type or an empty image.
std::string encodeJpeg(const cv::Mat& image, int quality = 95);

// encodePng or encodeJpeg by a file extension (".png", ".jpg", ".jpeg"; any case).
// Throws std::invalid_argument for another extension.
std::string encodeImage(std::string_view extension, const cv::Mat& image);

}  // namespace semloc
