#include "semloc/io/astrobee_config.h"

#include <Eigen/Geometry>
#include <cmath>
#include <regex>
#include <sstream>
#include <vector>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace {

// The text without Lua comments ("--" to the end of the line).
std::string withoutComments(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    const auto c = line.find("--");
    out += (c == std::string::npos ? line : line.substr(0, c)) + "\n";
  }
  return out;
}

// The content of the brace block opened by the first '{' at or after `from`.
std::string braceBlock(const std::string& text, size_t from, const std::string& where) {
  const size_t open = text.find('{', from);
  if (open == std::string::npos) throw InputError(where + ": no '{' block");
  int depth = 0;
  for (size_t i = open; i < text.size(); ++i) {
    if (text[i] == '{') ++depth;
    if (text[i] == '}' && --depth == 0) return text.substr(open + 1, i - open - 1);
  }
  throw InputError(where + ": unbalanced braces");
}

// The position just after "key =" (a whole word) in `text`, npos when absent.
size_t afterKey(const std::string& text, const std::string& key) {
  const std::regex re("(^|[^A-Za-z0-9_])" + key + "\\s*=");
  std::smatch m;
  if (!std::regex_search(text, m, re)) return std::string::npos;
  return static_cast<size_t>(m.position(0) + m.length(0));
}

// A number or a sum of numbers ("0.1157+0.002", "-0.0422").
double evalNumber(const std::string& s, const std::string& where) {
  static const std::regex term(R"(\s*([+-]?)\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*)");
  double sum = 0;
  bool any = false;
  std::smatch m;
  std::string rest = s;
  while (!rest.empty() &&
         std::regex_search(rest, m, term, std::regex_constants::match_continuous)) {
    const double v = std::stod(m[2].str());
    sum += m[1].str() == "-" ? -v : v;
    any = true;
    rest = rest.substr(static_cast<size_t>(m.length(0)));
  }
  if (!any || !rest.empty() || !std::isfinite(sum))
    throw InputError(where + ": '" + s.substr(0, 40) + "' is not a number");
  return sum;
}

std::vector<double> numberList(const std::string& s, const std::string& where) {
  std::vector<double> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (item.find_first_not_of(" \t\r\n") != std::string::npos)
      out.push_back(evalNumber(item, where));
  return out;
}

}  // namespace

AstrobeeRobotCamera loadAstrobeeRobotCamera(const std::filesystem::path& path,
                                            const std::string& name) {
  const std::string text = withoutComments(readFile(path));
  const std::string where = path.string();
  AstrobeeRobotCamera out;
  const size_t cal = afterKey(text, "robot_camera_calibrations");
  if (cal == std::string::npos) throw InputError(where + ": no robot_camera_calibrations");
  const std::string cals = braceBlock(text, cal, where + ": robot_camera_calibrations");
  const size_t cam = afterKey(cals, name);
  if (cam == std::string::npos)
    throw InputError(where + ": no " + name + " in robot_camera_calibrations");
  const std::string block = braceBlock(cals, cam, where + ": " + name);
  const size_t k = afterKey(block, "intrinsic_matrix"), d = afterKey(block, "distortion_coeff");
  if (k == std::string::npos || d == std::string::npos)
    throw InputError(where + ": " + name + " needs intrinsic_matrix and distortion_coeff");
  const auto K = numberList(braceBlock(block, k, where + ": intrinsic_matrix"), where);
  if (K.size() != 9) throw InputError(where + ": " + name + ": intrinsic_matrix needs 9 numbers");
  Camera& c = out.camera;
  c.fx = K[0];
  c.fy = K[4];
  c.cx = K[2];
  c.cy = K[5];
  const size_t dstart = block.find_first_not_of(" \t\r\n", d);
  if (dstart != std::string::npos && block[dstart] == '{') {
    const auto dist = numberList(braceBlock(block, dstart, where + ": distortion_coeff"), where);
    if (dist.size() != 4 && dist.size() != 5)
      throw InputError(where + ": " + name + ": distortion_coeff needs 1, 4 or 5 numbers");
    c.model = CameraModel::kRadTan;
    for (size_t i = 0; i < dist.size(); ++i) c.radtan[i] = dist[i];
  } else {
    const size_t end = block.find_first_of(",}\n", dstart);
    c.model = CameraModel::kFov;
    c.w = evalNumber(block.substr(dstart, end - dstart), where + ": " + name + ".distortion_coeff");
  }
  // The camera's pose in the body frame.
  static const std::regex tf(
      R"(^\s*transform\s*\(\s*vec3\s*\(([^)]*)\)\s*,\s*quat4\s*\(([^)]*)\)\s*\))");
  const size_t t = afterKey(text, name + "_transform");
  std::smatch m;
  if (t != std::string::npos) {
    const std::string rest = text.substr(t);
    if (!std::regex_search(rest, m, tf))
      throw InputError(where + ": " + name + "_transform is not transform(vec3(...), quat4(...))");
    const auto v = numberList(m[1].str(), where), q = numberList(m[2].str(), where);
    if (v.size() != 3 || q.size() != 4)
      throw InputError(where + ": " + name + "_transform needs vec3(3) and quat4(4)");
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    if (quat.norm() < 1e-6) throw InputError(where + ": " + name + "_transform: zero quaternion");
    out.T_body_cam = makeRigid(quat.normalized(), {v[0], v[1], v[2]});
    out.has_transform = true;
  }
  return out;
}

}  // namespace semloc
