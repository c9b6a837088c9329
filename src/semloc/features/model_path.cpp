#include "semloc/features/model_path.h"

namespace semloc {

namespace fs = std::filesystem;

std::vector<fs::path> modelSearchPaths(const std::string& file_name,
                                       const std::string& explicit_path) {
  if (!explicit_path.empty()) return {fs::path(explicit_path)};
  std::vector<fs::path> out;
  for (const ResourceDir& d : resourceSearchDirs(ResourceKind::kModel))
    out.push_back(d.dir / file_name);
  return out;
}

bool modelAvailable(const std::string& file_name, const std::string& explicit_path) {
  for (const auto& p : modelSearchPaths(file_name, explicit_path)) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return true;
  }
  return false;
}

}  // namespace semloc
