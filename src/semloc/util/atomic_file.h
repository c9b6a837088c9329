#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

namespace semloc {

// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
// reader never sees a half-written file. Creates missing parent folders. Throws InputError.
void writeFileAtomic(const std::filesystem::path& path, std::string_view content);

// Encodes `image` by the extension of `path` (png, jpg, ...) and writes it atomically.
void writeImageAtomic(const std::filesystem::path& path, const cv::Mat& image);

// Reads a whole file; throws InputError naming the file when it cannot be read.
std::string readFile(const std::filesystem::path& path);
// Throws InputError naming the file unless it exists, is not a folder and is not larger than
// the largest file semloc reads (1 GiB); what readFile checks before it reads.
void checkInputFile(const std::filesystem::path& path);

}  // namespace semloc
