#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace semloc {

// Where semloc looks for a learned model file (e.g. "xfeat_640x480.onnx"), in this order:
//   1. an explicit path (`--model PATH`), used as given;
//   2. $SEMLOC_MODELS/<file_name> (a folder) when the variable is set;
//   3. models/<file_name> and ../shared/models/<file_name> relative to the working folder;
//   4. <configured shared folder>/models/<file_name> (CMake's SEMLOC_SHARED_DIR at build time).
// Models are never downloaded. This is the one place of the rule: extend the list here.
std::vector<std::filesystem::path> modelSearchPaths(const std::string& file_name,
                                                    const std::string& explicit_path = "");

// The first existing file of modelSearchPaths. Throws InputError naming the explicit path when
// it does not exist, else every place searched.
std::filesystem::path findModel(const std::string& file_name,
                                const std::string& explicit_path = "");

// Whether findModel would succeed.
bool modelAvailable(const std::string& file_name, const std::string& explicit_path = "");

}  // namespace semloc
