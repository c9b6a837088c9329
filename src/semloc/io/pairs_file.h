#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace semloc {

// Reads a pairs file, hloc's pairs text: "image_a image_b" per line ('#' comments and blank lines
// allowed). Throws InputError naming the file and the line (not two names, no pair at all).
std::vector<std::pair<std::string, std::string>> readPairs(const std::filesystem::path& path);

}  // namespace semloc
