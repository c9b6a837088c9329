#include "semloc/io/trajectory.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace {

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> words;
  std::string w;
  while (ss >> w) words.push_back(w);
  return words;
}

double parseDouble(const std::string& token) {
  size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(token, &pos);
  } catch (const std::exception&) {
    throw InputError("not a number: '" + token + "'");
  }
  if (pos != token.size()) throw InputError("not a number: '" + token + "'");
  if (!std::isfinite(v)) throw InputError("not a finite number: '" + token + "'");
  return v;
}

// Calls fn(line_number, words) for each data line.
template <typename Fn>
void forEachDataLine(const std::filesystem::path& path, Fn fn) {
  std::istringstream in(readFile(path));
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    for (char& ch : line)
      if (ch == ',') ch = ' ';
    const auto words = splitWords(line);
    if (words.empty()) continue;
    try {
      fn(number, words);
    } catch (const InputError& e) {
      throw InputError(path.string() + ":" + std::to_string(number) + ": " + e.what());
    }
  }
}

Rigid3 parsePose(const std::vector<std::string>& w, size_t first) {
  double v[7];
  for (int i = 0; i < 7; ++i) v[i] = parseDouble(w[first + i]);
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  const double n = q.norm();
  if (n < 0.5 || n > 1.5)
    throw InputError("quaternion norm " + std::to_string(n) + " is far from 1");
  return makeRigid(q, Eigen::Vector3d(v[0], v[1], v[2]));
}

}  // namespace

int64_t parseTimestamp(const std::string& token) {
  if (token.find_first_of(".eE") != std::string::npos) {
    const double s = parseDouble(token);
    if (std::abs(s) >= 9.2e9)  // int64 nanoseconds reach 9.22e9 s
      throw InputError("timestamp out of range: '" + token + "'");
    return static_cast<int64_t>(std::llround(s * 1e9));
  }
  size_t pos = 0;
  long long v = 0;
  try {
    v = std::stoll(token, &pos);
  } catch (const std::exception&) {
    throw InputError("not a timestamp: '" + token + "'");
  }
  if (pos != token.size()) throw InputError("not a timestamp: '" + token + "'");
  return v;
}

Trajectory readTrajectory(const std::filesystem::path& path) {
  Trajectory out;
  forEachDataLine(path, [&](int, const std::vector<std::string>& w) {
    if (w.size() != 8)
      throw InputError("expected 'timestamp tx ty tz qx qy qz qw' (8 values), got " +
                       std::to_string(w.size()));
    out.push_back({parseTimestamp(w[0]), parsePose(w, 1)});
  });
  return out;
}

void writeTrajectory(const std::filesystem::path& path, const Trajectory& trajectory) {
  std::ostringstream out;
  out << "# timestamp_ns tx ty tz qx qy qz qw (camera-to-world)\n";
  out << std::setprecision(17);
  for (const auto& p : trajectory) {
    const Eigen::Quaterniond q(p.T_world_cam.linear());
    const Eigen::Vector3d t = p.T_world_cam.translation();
    out << p.timestamp_ns << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' '
        << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  writeFileAtomic(path, out.str());
}

std::map<std::string, Rigid3> readNamedPoses(const std::filesystem::path& path) {
  std::map<std::string, Rigid3> out;
  forEachDataLine(path, [&](int, const std::vector<std::string>& w) {
    if (w.size() != 8)
      throw InputError("expected 'name tx ty tz qx qy qz qw' (8 values), got " +
                       std::to_string(w.size()));
    if (!out.emplace(w[0], parsePose(w, 1)).second)
      throw InputError("duplicate image name '" + w[0] + "'");
  });
  return out;
}

std::vector<std::pair<int64_t, std::string>> readImageList(const std::filesystem::path& path) {
  std::vector<std::pair<int64_t, std::string>> out;
  forEachDataLine(path, [&](int, const std::vector<std::string>& w) {
    if (w.size() != 2) throw InputError("expected 'timestamp path'");
    out.emplace_back(parseTimestamp(w[0]), w[1]);
  });
  return out;
}

bool looksLikeTrajectory(const std::filesystem::path& path) {
  bool result = false, decided = false;
  try {
    forEachDataLine(path, [&](int, const std::vector<std::string>& w) {
      if (decided) return;
      decided = true;
      try {
        parseTimestamp(w[0]);
        result = true;
      } catch (const InputError&) {
        result = false;
      }
    });
  } catch (const InputError&) {
    throw;
  }
  return result;
}

}  // namespace semloc
