#include "semloc/io/image.h"

#include <string>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/image_codec.h"

namespace semloc {

namespace {

uint32_t bigEndian(std::string_view b, size_t at, int n) {
  uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

std::optional<cv::Size> pngSize(std::string_view b) {
  if (b.size() < 24 || b.substr(12, 4) != "IHDR") return std::nullopt;
  const uint32_t w = bigEndian(b, 16, 4), h = bigEndian(b, 20, 4);
  if (w > 0x7fffffffu || h > 0x7fffffffu) return std::nullopt;
  return cv::Size(static_cast<int>(w), static_cast<int>(h));
}

// Walks the JPEG markers to the first start-of-frame (SOF0..SOF15 but DHT, JPG, DAC).
std::optional<cv::Size> jpegSize(std::string_view b) {
  size_t pos = 2;
  while (pos + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[pos]) != 0xFF) return std::nullopt;
    const unsigned m = static_cast<unsigned char>(b[pos + 1]);
    if (m == 0xFF) {  // fill byte
      ++pos;
      continue;
    }
    pos += 2;
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD8)) continue;  // markers without a length
    if (m == 0xD9 || m == 0xDA) return std::nullopt;      // end of image, start of scan
    const uint32_t length = bigEndian(b, pos, 2);
    if (length < 2) return std::nullopt;
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      if (pos + 7 > b.size()) return std::nullopt;
      return cv::Size(static_cast<int>(bigEndian(b, pos + 5, 2)),
                      static_cast<int>(bigEndian(b, pos + 3, 2)));
    }
    pos += length;
  }
  return std::nullopt;
}

std::string tooLarge(const std::filesystem::path& path, cv::Size size) {
  return path.string() + ": " + std::to_string(size.width) + "x" + std::to_string(size.height) +
         " image, more than the largest semloc decodes (" + std::to_string(kMaxImagePixels) +
         " pixels)";
}

bool withinLimit(cv::Size s) {
  return static_cast<int64_t>(s.width) * static_cast<int64_t>(s.height) <= kMaxImagePixels;
}

}  // namespace

std::optional<cv::Size> encodedImageSize(std::string_view bytes) {
  if (bytes.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return pngSize(bytes);
  if (bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
      static_cast<unsigned char>(bytes[1]) == 0xD8)
    return jpegSize(bytes);
  return std::nullopt;
}

cv::Mat loadGray(const std::filesystem::path& path) {
  const std::string bytes = readFile(path);
  if (const auto size = encodedImageSize(bytes); size && !withinLimit(*size))
    throw InputError(tooLarge(path, *size));
  // The decoder checks the limit again on its own reading of the header: a JPEG whose markers
  // this file's walker gives up on may still decode (libjpeg skips stray bytes).
  cv::Size refused;
  const cv::Mat img = decodeImage(bytes, DecodeColor::kGray, kMaxImagePixels, &refused);
  if (refused.width > 0) throw InputError(tooLarge(path, refused));
  if (img.empty())
    throw InputError(path.string() + ": not a readable image (corrupt, or neither PNG nor JPEG)");
  if (!withinLimit(img.size())) throw InputError(tooLarge(path, img.size()));
  return img;
}

cv::Size imageSize(const std::filesystem::path& path) { return loadGray(path).size(); }

}  // namespace semloc
