#include <iostream>

#include "commands.h"
#include "semloc/version.h"

namespace semloc::cli {

void registerVersion(CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print the semloc version");
  cmd->callback([] { std::cout << "semloc " << kVersion << "\n"; });
}

}  // namespace semloc::cli
