#pragma once

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string_view>

namespace semloc {

// The largest image semloc decodes: 64 Mpx (e.g. 8192x8192; Astrobee's nav_cam gives 1.2 Mpx).
// PNG and JPEG sizes are read from the header and refused before decoding; other formats after
// decoding (OpenCV itself refuses more than 2^30 pixels).
inline constexpr int64_t kMaxImagePixels = int64_t{1} << 26;

// The width and height in a PNG or JPEG header; nullopt for other formats or a header that
// cannot be read (the decoder then decides).
std::optional<cv::Size> encodedImageSize(std::string_view bytes);

// Reads an image as 8-bit grayscale; throws InputError naming the file when it is missing or
// cannot be decoded.
cv::Mat loadGray(const std::filesystem::path& path);

// Size of an image without keeping its pixels (decodes it; throws InputError).
cv::Size imageSize(const std::filesystem::path& path);

}  // namespace semloc
