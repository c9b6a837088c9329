#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

namespace semloc {

// Reads an image as 8-bit grayscale; throws InputError naming the file when it is missing or
// cannot be decoded.
cv::Mat loadGray(const std::filesystem::path& path);

// Size of an image without keeping its pixels (decodes it; throws InputError).
cv::Size imageSize(const std::filesystem::path& path);

}  // namespace semloc
