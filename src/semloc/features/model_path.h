#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "semloc/util/resource_paths.h"

namespace semloc {

// Learned model files (e.g. "xfeat_640x480.onnx") are found by util/resource_paths' findModel:
//   1. an explicit path (`--model PATH`), used as given;
//   2. $SEMLOC_MODELS/<file_name> (a folder) when the variable is set;
//   3. beside the running executable, <exe dir>/../share/semloc/models/<file_name> (the build
//      tree links it to the source tree's models/; an install has its own copy).
// Models are never downloaded. The helpers below follow the same rule.

// Every place findModel looks for `file_name`, in order (the explicit path alone when given).
std::vector<std::filesystem::path> modelSearchPaths(const std::string& file_name,
                                                    const std::string& explicit_path = "");
// Whether findModel(file_name, explicit_path) would succeed.
bool modelAvailable(const std::string& file_name, const std::string& explicit_path = "");

}  // namespace semloc
