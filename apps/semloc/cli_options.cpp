// Option parsers shared by several subcommands.
#include <sstream>

#include "commands.h"
#include "semloc/util/error.h"

namespace semloc::cli {

void parseDynamic(const std::string& text, ExtractorOptions* o) {
  const auto colon = text.find(':');
  require(colon != std::string::npos, "--dynamic expects MIN:MAX, got '" + text + "'");
  try {
    o->dynamic_min = std::stoi(text.substr(0, colon));
    o->dynamic_max = std::stoi(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw OptionError("--dynamic expects MIN:MAX with integers, got '" + text + "'");
  }
  require(o->dynamic_min > 0 && o->dynamic_max >= o->dynamic_min,
          "--dynamic needs 0 < MIN <= MAX, got '" + text + "'");
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace semloc::cli
