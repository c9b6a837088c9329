#include "semloc/io/hugin_pto.h"

#include <cmath>
#include <sstream>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace {

constexpr double kMaxImageIndex = 1e6;  // control point image numbers ("n", "N")

}  // namespace

HuginProject readHuginProject(const std::filesystem::path& path) {
  std::istringstream in(readFile(path));
  HuginProject project;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream ls(line);
    std::string kind;
    ls >> kind;
    if (kind == "i") {
      const auto q = line.find(" n\"");
      if (q == std::string::npos) continue;
      const auto end = line.find('"', q + 3);
      project.images.push_back(line.substr(q + 3, end - q - 3));
    } else if (kind == "c") {
      ControlPoint cp;
      int seen = 0;
      std::string tok;
      while (ls >> tok) {
        if (tok.size() < 2) continue;
        const char key = tok[0];
        double v = 0;
        try {
          v = std::stod(tok.substr(1));
        } catch (const std::exception&) {
          v = NAN;
        }
        const bool index = key == 'n' || key == 'N';
        if (!std::isfinite(v) || (index && (v < 0 || v > kMaxImageIndex || v != std::floor(v))))
          throw InputError(path.string() + ":" + std::to_string(number) +
                           ": bad control point field '" + tok + "'");
        switch (key) {
          case 'n':
            cp.image0 = static_cast<int>(v);
            seen |= 1;
            break;
          case 'N':
            cp.image1 = static_cast<int>(v);
            seen |= 2;
            break;
          case 'x':
            cp.p0.x = v;
            seen |= 4;
            break;
          case 'y':
            cp.p0.y = v;
            seen |= 8;
            break;
          case 'X':
            cp.p1.x = v;
            seen |= 16;
            break;
          case 'Y':
            cp.p1.y = v;
            seen |= 32;
            break;
          default:
            break;
        }
      }
      if (seen != 63)
        throw InputError(path.string() + ":" + std::to_string(number) +
                         ": control point needs n, N, x, y, X, Y");
      project.control_points.push_back(cp);
    }
  }
  return project;
}

}  // namespace semloc
