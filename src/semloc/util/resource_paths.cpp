#include "semloc/util/resource_paths.h"

#include <cstdlib>
#include <system_error>

#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

std::string resourceKindName(ResourceKind kind) {
  return kind == ResourceKind::kData ? "data" : "models";
}

std::string resourceEnvVar(ResourceKind kind) {
  return kind == ResourceKind::kData ? "SEMLOC_DATA" : "SEMLOC_MODELS";
}

fs::path executablePath() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

std::vector<ResourceDir> resourceSearchDirs(ResourceKind kind) {
  std::vector<ResourceDir> dirs;
  const std::string var = resourceEnvVar(kind);
  if (const char* env = std::getenv(var.c_str()); env && *env) dirs.push_back({env, var});
  const fs::path exe = executablePath();
  if (!exe.empty())
    dirs.push_back({(exe.parent_path() / ".." / "share" / "semloc" / resourceKindName(kind))
                        .lexically_normal(),
                    "beside the executable"});
  return dirs;
}

namespace {

std::string notFoundMessage(ResourceKind kind, const std::string& name,
                            const std::vector<ResourceDir>& dirs, const std::string& option) {
  std::string m = resourceKindName(kind) + " '" + name + "' not found; looked in:";
  for (const auto& d : dirs) m += "\n  " + (d.dir / name).string() + " (" + d.origin + ")";
  if (dirs.empty()) m += " nowhere (" + resourceEnvVar(kind) + " unset, executable unknown)";
  m += "\nfix: ";
  if (!option.empty()) m += "pass " + option + ", or ";
  m += "set " + resourceEnvVar(kind) + "=DIR (a folder holding " + name +
       "), or run an installed semloc (PREFIX/share/semloc/" + resourceKindName(kind) + ")";
  return m;
}

}  // namespace

fs::path findResource(ResourceKind kind, const std::string& name, const fs::path& explicit_path,
                      const std::string& option) {
  std::error_code ec;
  if (!explicit_path.empty()) {
    if (!fs::exists(explicit_path, ec))
      throw InputError(explicit_path.string() + ": not found" +
                       (option.empty() ? std::string() : " (given by " + option + ")"));
    return explicit_path;
  }
  const auto dirs = resourceSearchDirs(kind);
  for (const auto& d : dirs)
    if (fs::exists(d.dir / name, ec)) return d.dir / name;
  throw InputError(notFoundMessage(kind, name, dirs, option));
}

}  // namespace semloc
