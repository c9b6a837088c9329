#include <memory>

#include "commands.h"
#include "semloc/util/error.h"

namespace semloc::cli {

std::function<void()> addHlocOptions(CLI::App* cmd, std::optional<HlocMatchFiles>& files,
                                     const std::string& scope) {
  auto given = std::make_shared<HlocMatchFiles>();
  auto* f = cmd->add_option("--hloc-features", given->features,
                            scope + "hloc's features.h5 (keypoints per image name)");
  auto* m = cmd->add_option("--hloc-matches", given->matches,
                            scope +
                                "hloc's matches.h5 (matches0 per pair): these matches "
                                "instead of semloc's, in mode baseline or post");
  f->needs(m);
  m->needs(f);
  return [given, &files] {
    if (!given->features.empty()) files = *given;
  };
}

}  // namespace semloc::cli
