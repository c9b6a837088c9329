#include "semloc/features/model_path.h"

#include <cstdlib>

#include "semloc/util/error.h"

#ifndef SEMLOC_DEFAULT_MODEL_DIR
#define SEMLOC_DEFAULT_MODEL_DIR ""
#endif

namespace semloc {

namespace fs = std::filesystem;

std::vector<fs::path> modelSearchPaths(const std::string& file_name,
                                       const std::string& explicit_path) {
  if (!explicit_path.empty()) return {fs::path(explicit_path)};
  std::vector<fs::path> out;
  if (const char* env = std::getenv("SEMLOC_MODELS"); env && *env)
    out.push_back(fs::path(env) / file_name);
  out.push_back(fs::path("models") / file_name);
  out.push_back(fs::path("..") / "shared" / "models" / file_name);
  if (const std::string configured = SEMLOC_DEFAULT_MODEL_DIR; !configured.empty())
    out.push_back(fs::path(configured) / file_name);
  return out;
}

fs::path findModel(const std::string& file_name, const std::string& explicit_path) {
  const auto candidates = modelSearchPaths(file_name, explicit_path);
  for (const auto& p : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
  }
  if (!explicit_path.empty()) throw InputError(explicit_path + ": model file not found");
  std::string searched;
  for (const auto& p : candidates) searched += (searched.empty() ? "" : ", ") + p.string();
  throw InputError(file_name + ": model file not found (searched " + searched +
                   "; give --model PATH or set SEMLOC_MODELS to its folder)");
}

bool modelAvailable(const std::string& file_name, const std::string& explicit_path) {
  for (const auto& p : modelSearchPaths(file_name, explicit_path)) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return true;
  }
  return false;
}

}  // namespace semloc
