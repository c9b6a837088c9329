#include <filesystem>
#include <iostream>

#include "commands.h"
#include "semloc/util/resource_paths.h"
#include "semloc/version.h"

namespace semloc::cli {

namespace {

// Where the shipped data and models are found (resource_paths.h), or that they are not.
void printResourceDir(ResourceKind kind) {
  std::error_code ec;
  for (const ResourceDir& d : resourceSearchDirs(kind))
    if (std::filesystem::is_directory(d.dir, ec)) {
      std::cout << resourceKindName(kind) << ": " << d.dir.string() << " (" << d.origin << ")\n";
      return;
    }
  std::cout << resourceKindName(kind) << ": not found (set " << resourceEnvVar(kind) << "=DIR)\n";
}

}  // namespace

void registerVersion(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "version", "Print the semloc version and where its data and models are found");
  cmd->callback([] {
    std::cout << "semloc " << kVersion << "\n";
    printResourceDir(ResourceKind::kData);
    printResourceDir(ResourceKind::kModel);
  });
}

}  // namespace semloc::cli
