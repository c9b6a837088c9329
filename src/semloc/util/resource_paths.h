#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace semloc {

// Run-time lookup of what semloc ships beside its code: data (the synthetic benchmark's ISS
// images, share/semloc/data) and learned models (share/semloc/models). No path is baked in at
// build time, so the same binary works from the build tree, from any install prefix and from a
// relocated package. Every user of a shipped file (textures, XFeat, detectors) goes through
// findData() / findModel(); their order:
//   1. an explicit path (a command-line option such as --textures DIR or --model FILE): used as
//      is, an InputError when it does not exist;
//   2. the environment: SEMLOC_DATA / SEMLOC_MODELS, a folder holding the data / model files;
//   3. beside the running executable: <exe dir>/../share/semloc/{data,models}. The install
//      prefix has bin/semloc and share/semloc/; the build tree has bin/, tests/ and bench/
//      beside share/semloc/, whose data and models are links to the source tree's data/ and
//      models/ (made at configure time).
// A resource found nowhere is an InputError that lists every place looked at and how to point
// semloc at it; nobody falls back silently to something else.
enum class ResourceKind { kData, kModel };

// "data" / "models", the folder name under share/semloc/.
std::string resourceKindName(ResourceKind kind);
// "SEMLOC_DATA" / "SEMLOC_MODELS".
std::string resourceEnvVar(ResourceKind kind);

// The running executable (from /proc/self/exe); empty when unknown.
std::filesystem::path executablePath();

// One place where a resource may be, with where that place comes from (for messages).
struct ResourceDir {
  std::filesystem::path dir;
  std::string origin;  // e.g. "SEMLOC_DATA" or "beside the executable"
};

// Steps 2 and 3 above in order, whether or not the folders exist.
std::vector<ResourceDir> resourceSearchDirs(ResourceKind kind);

// The resource `name` (a file or folder, relative to a search folder): explicit_path when not
// empty, else the first existing <dir>/<name> of resourceSearchDirs(kind). `option` names the
// command-line option that sets explicit_path (for the message), may be empty. Throws
// InputError when not found.
std::filesystem::path findResource(ResourceKind kind, const std::string& name,
                                   const std::filesystem::path& explicit_path = {},
                                   const std::string& option = "");

inline std::filesystem::path findData(const std::string& name,
                                      const std::filesystem::path& explicit_path = {},
                                      const std::string& option = "") {
  return findResource(ResourceKind::kData, name, explicit_path, option);
}
inline std::filesystem::path findModel(const std::string& name,
                                       const std::filesystem::path& explicit_path = {},
                                       const std::string& option = "") {
  return findResource(ResourceKind::kModel, name, explicit_path, option);
}

}  // namespace semloc
