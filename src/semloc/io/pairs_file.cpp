#include "semloc/io/pairs_file.h"

#include <sstream>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

std::vector<std::pair<std::string, std::string>> readPairs(const std::filesystem::path& path) {
  std::istringstream in(readFile(path));
  std::vector<std::pair<std::string, std::string>> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ls(line);
    std::vector<std::string> w;
    std::string s;
    while (ls >> s) w.push_back(s);
    if (w.empty()) continue;
    if (w.size() != 2)
      throw InputError(path.string() + ":" + std::to_string(number) +
                       ": expected 'image_a image_b'");
    out.emplace_back(w[0], w[1]);
  }
  if (out.empty()) throw InputError(path.string() + ": no pairs");
  return out;
}

}  // namespace semloc
