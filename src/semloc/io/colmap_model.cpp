#include "semloc/io/colmap_model.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>
#include <utility>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

namespace {

// COLMAP 3.8's camera models in the order of their ids, with their parameter counts.
const std::vector<std::pair<std::string, int>>& colmapModels() {
  static const std::vector<std::pair<std::string, int>> models = {{"SIMPLE_PINHOLE", 3},
                                                                  {"PINHOLE", 4},
                                                                  {"SIMPLE_RADIAL", 4},
                                                                  {"RADIAL", 5},
                                                                  {"OPENCV", 8},
                                                                  {"OPENCV_FISHEYE", 8},
                                                                  {"FULL_OPENCV", 12},
                                                                  {"FOV", 5},
                                                                  {"SIMPLE_RADIAL_FISHEYE", 4},
                                                                  {"RADIAL_FISHEYE", 5},
                                                                  {"THIN_PRISM_FISHEYE", 12}};
  return models;
}

int modelId(const std::string& name) {
  const auto& m = colmapModels();
  for (size_t i = 0; i < m.size(); ++i)
    if (m[i].first == name) return static_cast<int>(i);
  return -1;
}

// ---- text ------------------------------------------------------------------------------------

// One line's whitespace-separated fields, parsed with the file and line number in every error.
class Fields {
 public:
  Fields(const std::string& line, std::string where) : where_(std::move(where)) {
    std::istringstream in(line);
    for (std::string f; in >> f;) f_.push_back(f);
  }
  size_t size() const { return f_.size(); }
  void need(size_t n, const std::string& what) const {
    if (f_.size() < n)
      throw InputError(where_ + ": truncated " + what + " (" + std::to_string(f_.size()) +
                       " fields, need " + std::to_string(n) + ")");
  }
  const std::string& str(size_t i) const { return f_.at(i); }
  double real(size_t i) const {
    double v = 0;
    const auto& s = f_.at(i);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
      throw InputError(where_ + ": field " + std::to_string(i + 1) + " '" + s.substr(0, 32) +
                       "' is not a finite number");
    return v;
  }
  template <typename T>
  T integer(size_t i) const {
    T v = 0;
    const auto& s = f_.at(i);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      throw InputError(where_ + ": field " + std::to_string(i + 1) + " '" + s.substr(0, 32) +
                       "' is not an integer in range");
    return v;
  }

 private:
  std::vector<std::string> f_;
  std::string where_;
};

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  return s.substr(b);
}

// Reads a text file's lines with their numbers.
std::vector<std::pair<int, std::string>> textLines(const fs::path& path) {
  std::istringstream in(readFile(path));
  std::vector<std::pair<int, std::string>> out;
  int n = 0;
  for (std::string line; std::getline(in, line);) out.emplace_back(++n, trimmed(line));
  return out;
}

bool skipped(const std::string& line) { return line.empty() || line[0] == '#'; }

void readCamerasText(const fs::path& path, ColmapModel& m) {
  for (const auto& [n, line] : textLines(path)) {
    if (skipped(line)) continue;
    const std::string where = path.string() + ":" + std::to_string(n);
    const Fields f(line, where);
    f.need(4, "camera line");
    ColmapCamera c;
    c.id = f.integer<uint32_t>(0);
    c.model = f.str(1);
    c.width = f.integer<uint64_t>(2);
    c.height = f.integer<uint64_t>(3);
    const int np =
        modelId(c.model) < 0 ? static_cast<int>(f.size()) - 4 : colmapModelParams(c.model);
    f.need(4 + static_cast<size_t>(np), "camera line");
    for (int i = 0; i < np; ++i) c.params.push_back(f.real(4 + static_cast<size_t>(i)));
    if (!m.cameras.emplace(c.id, c).second)
      throw InputError(where + ": camera " + std::to_string(c.id) + " given twice");
  }
}

void readImagesText(const fs::path& path, ColmapModel& m) {
  const auto lines = textLines(path);
  for (size_t i = 0; i < lines.size(); ++i) {
    if (skipped(lines[i].second)) continue;
    const std::string where = path.string() + ":" + std::to_string(lines[i].first);
    const Fields f(lines[i].second, where);
    f.need(10, "image line");
    ColmapImage im;
    im.id = f.integer<uint32_t>(0);
    im.q_cam_world = Eigen::Quaterniond(f.real(1), f.real(2), f.real(3), f.real(4));
    im.t_cam_world = {f.real(5), f.real(6), f.real(7)};
    im.camera_id = f.integer<uint32_t>(8);
    im.name = f.str(9);
    if (i + 1 >= lines.size())
      throw InputError(where + ": truncated: image " + std::to_string(im.id) +
                       " has no POINTS2D line");
    ++i;
    const Fields p(lines[i].second, path.string() + ":" + std::to_string(lines[i].first));
    if (p.size() % 3 != 0) p.need((p.size() / 3 + 1) * 3, "POINTS2D line");
    for (size_t k = 0; k < p.size(); k += 3)
      im.points.push_back({p.real(k), p.real(k + 1), p.integer<int64_t>(k + 2)});
    if (!m.images.emplace(im.id, im).second)
      throw InputError(where + ": image " + std::to_string(im.id) + " given twice");
  }
}

void readPointsText(const fs::path& path, ColmapModel& m) {
  for (const auto& [n, line] : textLines(path)) {
    if (skipped(line)) continue;
    const std::string where = path.string() + ":" + std::to_string(n);
    const Fields f(line, where);
    f.need(8, "point line");
    ColmapPoint3D p;
    p.id = f.integer<uint64_t>(0);
    p.xyz = {f.real(1), f.real(2), f.real(3)};
    for (int c = 0; c < 3; ++c) p.rgb[c] = f.integer<uint8_t>(4 + static_cast<size_t>(c));
    p.error = f.real(7);
    if ((f.size() - 8) % 2 != 0) f.need(f.size() + 1, "point track");
    for (size_t k = 8; k < f.size(); k += 2)
      p.track.push_back({f.integer<uint32_t>(k), f.integer<uint32_t>(k + 1)});
    if (!m.points.emplace(p.id, p).second)
      throw InputError(where + ": point " + std::to_string(p.id) + " given twice");
  }
}

// ---- binary ----------------------------------------------------------------------------------

class BinaryReader {
 public:
  explicit BinaryReader(const fs::path& path) : path_(path), data_(readFile(path)) {}
  template <typename T>
  T read() {
    if (data_.size() - pos_ < sizeof(T))
      throw InputError(path_.string() + ": truncated at byte " + std::to_string(pos_) + " of " +
                       std::to_string(data_.size()));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double real() {
    const double v = read<double>();
    if (!std::isfinite(v)) throw InputError(where() + ": number not finite");
    return v;
  }
  std::string cstring() {
    const size_t end = data_.find('\0', pos_);
    if (end == std::string::npos) throw InputError(where() + ": truncated image name");
    std::string s = data_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return s;
  }
  // A count of items of at least `bytes_each` bytes: refused when the rest cannot hold them.
  uint64_t count(size_t bytes_each) {
    const uint64_t n = read<uint64_t>();
    if (n > (data_.size() - pos_) / bytes_each)
      throw InputError(where() + ": truncated (count " + std::to_string(n) +
                       " exceeds the rest of the file)");
    return n;
  }
  void finish() const {
    if (pos_ != data_.size()) throw InputError(where() + ": unexpected bytes after the model");
  }
  std::string where() const { return path_.string() + " at byte " + std::to_string(pos_); }

 private:
  fs::path path_;
  std::string data_;
  size_t pos_ = 0;
};

void readCamerasBinary(const fs::path& path, ColmapModel& m) {
  BinaryReader r(path);
  const uint64_t n = r.count(24);
  for (uint64_t i = 0; i < n; ++i) {
    ColmapCamera c;
    c.id = r.read<uint32_t>();
    const int id = r.read<int32_t>();
    if (id < 0 || id >= static_cast<int>(colmapModels().size()))
      throw InputError(r.where() + ": unknown camera model id " + std::to_string(id));
    c.model = colmapModels()[static_cast<size_t>(id)].first;
    c.width = r.read<uint64_t>();
    c.height = r.read<uint64_t>();
    for (int k = 0; k < colmapModels()[static_cast<size_t>(id)].second; ++k)
      c.params.push_back(r.real());
    if (!m.cameras.emplace(c.id, c).second)
      throw InputError(r.where() + ": camera " + std::to_string(c.id) + " given twice");
  }
  r.finish();
}

void readImagesBinary(const fs::path& path, ColmapModel& m) {
  BinaryReader r(path);
  const uint64_t n = r.count(73);
  for (uint64_t i = 0; i < n; ++i) {
    ColmapImage im;
    im.id = r.read<uint32_t>();
    const double qw = r.real(), qx = r.real(), qy = r.real(), qz = r.real();
    im.q_cam_world = Eigen::Quaterniond(qw, qx, qy, qz);
    const double tx = r.real(), ty = r.real(), tz = r.real();
    im.t_cam_world = {tx, ty, tz};
    im.camera_id = r.read<uint32_t>();
    im.name = r.cstring();
    const uint64_t np = r.count(24);
    im.points.resize(np);
    for (auto& p : im.points) {
      p.x = r.real();
      p.y = r.real();
      p.point3d_id = static_cast<int64_t>(r.read<uint64_t>());  // 2^64 - 1 (none) -> -1
    }
    if (!m.images.emplace(im.id, im).second)
      throw InputError(r.where() + ": image " + std::to_string(im.id) + " given twice");
  }
  r.finish();
}

void readPointsBinary(const fs::path& path, ColmapModel& m) {
  BinaryReader r(path);
  const uint64_t n = r.count(51);
  for (uint64_t i = 0; i < n; ++i) {
    ColmapPoint3D p;
    p.id = r.read<uint64_t>();
    const double x = r.real(), y = r.real(), z = r.real();
    p.xyz = {x, y, z};
    for (auto& c : p.rgb) c = r.read<uint8_t>();
    p.error = r.real();
    p.track.resize(r.count(8));
    for (auto& t : p.track) {
      t.image_id = r.read<uint32_t>();
      t.point2d_idx = r.read<uint32_t>();
    }
    if (!m.points.emplace(p.id, p).second)
      throw InputError(r.where() + ": point " + std::to_string(p.id) + " given twice");
  }
  r.finish();
}

// Every reference resolves and every pose is usable.
void checkModel(const ColmapModel& m, const fs::path& dir) {
  const std::string d = dir.string();
  for (const auto& [id, im] : m.images) {
    const std::string where = d + ": image " + std::to_string(id) + " ('" + im.name + "')";
    if (!m.cameras.count(im.camera_id))
      throw InputError(where + ": camera " + std::to_string(im.camera_id) + " is not in the model");
    if (im.q_cam_world.norm() < 1e-6) throw InputError(where + ": zero rotation quaternion");
    for (const auto& p : im.points)
      if (p.point3d_id >= 0 && !m.points.count(static_cast<uint64_t>(p.point3d_id)))
        throw InputError(where + ": 2D point refers to missing 3D point " +
                         std::to_string(p.point3d_id));
  }
  for (const auto& [id, p] : m.points)
    for (const auto& t : p.track) {
      const auto it = m.images.find(t.image_id);
      if (it == m.images.end() || t.point2d_idx >= it->second.points.size())
        throw InputError(d + ": point " + std::to_string(id) + ": track element (" +
                         std::to_string(t.image_id) + ", " + std::to_string(t.point2d_idx) +
                         ") is not in the model");
    }
}

template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

std::string formatCameras(const ColmapModel& m) {
  std::ostringstream o;
  o << std::setprecision(17) << "# Camera list with one line of data per camera:\n"
    << "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
    << "# Number of cameras: " << m.cameras.size() << "\n";
  for (const auto& [id, c] : m.cameras) {
    o << id << " " << c.model << " " << c.width << " " << c.height;
    for (double p : c.params) o << " " << p;
    o << "\n";
  }
  return o.str();
}

std::string formatImages(const ColmapModel& m) {
  std::ostringstream o;
  o << std::setprecision(17) << "# Image list with two lines of data per image:\n"
    << "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
    << "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
    << "# Number of images: " << m.images.size() << "\n";
  for (const auto& [id, im] : m.images) {
    if (im.name.find_first_of(" \t\r\n") != std::string::npos)
      throw InputError("image name '" + im.name + "' has white space (COLMAP's text format)");
    const auto& q = im.q_cam_world;
    const auto& t = im.t_cam_world;
    o << id << " " << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << " " << t.x() << " "
      << t.y() << " " << t.z() << " " << im.camera_id << " " << im.name << "\n";
    for (size_t k = 0; k < im.points.size(); ++k)
      o << (k ? " " : "") << im.points[k].x << " " << im.points[k].y << " "
        << im.points[k].point3d_id;
    o << "\n";
  }
  return o.str();
}

std::string formatPoints(const ColmapModel& m) {
  std::ostringstream o;
  o << std::setprecision(17) << "# 3D point list with one line of data per point:\n"
    << "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
    << "# Number of points: " << m.points.size() << "\n";
  for (const auto& [id, p] : m.points) {
    o << id << " " << p.xyz.x() << " " << p.xyz.y() << " " << p.xyz.z() << " " << int(p.rgb[0])
      << " " << int(p.rgb[1]) << " " << int(p.rgb[2]) << " " << p.error;
    for (const auto& t : p.track) o << " " << t.image_id << " " << t.point2d_idx;
    o << "\n";
  }
  return o.str();
}

}  // namespace

int colmapModelId(const std::string& model) { return modelId(model); }

int colmapModelParams(const std::string& model) {
  const int id = modelId(model);
  if (id < 0) throw InputError("unknown COLMAP camera model '" + model + "'");
  return colmapModels()[static_cast<size_t>(id)].second;
}

ColmapModel readColmapModel(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a folder");
  ColmapModel m;
  const bool text = fs::exists(dir / "cameras.txt");
  const std::string ext = text ? ".txt" : ".bin";
  for (const char* name : {"cameras", "images", "points3D"})
    if (!fs::exists(dir / (name + ext)))
      throw InputError(dir.string() + ": no " + name + ext +
                       (text ? "" : " (nor a text model: cameras.txt)"));
  if (text) {
    readCamerasText(dir / "cameras.txt", m);
    readImagesText(dir / "images.txt", m);
    readPointsText(dir / "points3D.txt", m);
  } else {
    readCamerasBinary(dir / "cameras.bin", m);
    readImagesBinary(dir / "images.bin", m);
    readPointsBinary(dir / "points3D.bin", m);
  }
  checkModel(m, dir);
  return m;
}

void writeColmapText(const fs::path& dir, const ColmapModel& m) {
  const std::string cameras = formatCameras(m), images = formatImages(m), points = formatPoints(m);
  writeFileAtomic(dir / "cameras.txt", cameras);
  writeFileAtomic(dir / "images.txt", images);
  writeFileAtomic(dir / "points3D.txt", points);
}

void writeColmapBinary(const fs::path& dir, const ColmapModel& m) {
  std::string cameras, images, points;
  put<uint64_t>(cameras, m.cameras.size());
  for (const auto& [id, c] : m.cameras) {
    put<uint32_t>(cameras, id);
    put<int32_t>(cameras, modelId(c.model));
    put<uint64_t>(cameras, c.width);
    put<uint64_t>(cameras, c.height);
    for (double p : c.params) put<double>(cameras, p);
  }
  put<uint64_t>(images, m.images.size());
  for (const auto& [id, im] : m.images) {
    put<uint32_t>(images, id);
    for (double v : {im.q_cam_world.w(), im.q_cam_world.x(), im.q_cam_world.y(), im.q_cam_world.z(),
                     im.t_cam_world.x(), im.t_cam_world.y(), im.t_cam_world.z()})
      put<double>(images, v);
    put<uint32_t>(images, im.camera_id);
    images.append(im.name).push_back('\0');
    put<uint64_t>(images, im.points.size());
    for (const auto& p : im.points) {
      put<double>(images, p.x);
      put<double>(images, p.y);
      put<uint64_t>(images, static_cast<uint64_t>(p.point3d_id));
    }
  }
  put<uint64_t>(points, m.points.size());
  for (const auto& [id, p] : m.points) {
    put<uint64_t>(points, id);
    for (int k = 0; k < 3; ++k) put<double>(points, p.xyz[k]);
    for (uint8_t c : p.rgb) put<uint8_t>(points, c);
    put<double>(points, p.error);
    put<uint64_t>(points, p.track.size());
    for (const auto& t : p.track) {
      put<uint32_t>(points, t.image_id);
      put<uint32_t>(points, t.point2d_idx);
    }
  }
  writeFileAtomic(dir / "cameras.bin", cameras);
  writeFileAtomic(dir / "images.bin", images);
  writeFileAtomic(dir / "points3D.bin", points);
}

Camera cameraFromColmap(const ColmapCamera& c, const std::string& source) {
  const std::string where = source + ": camera " + std::to_string(c.id) + " (" + c.model + ")";
  const auto& p = c.params;
  Camera cam;
  cam.width = static_cast<int>(c.width);
  cam.height = static_cast<int>(c.height);
  if (modelId(c.model) >= 0 && c.params.size() != static_cast<size_t>(colmapModelParams(c.model)))
    throw InputError(where + ": wrong number of parameters");
  if (c.model == "SIMPLE_PINHOLE" || c.model == "SIMPLE_RADIAL" || c.model == "RADIAL") {
    cam.fx = cam.fy = p[0];
    cam.cx = p[1];
    cam.cy = p[2];
    if (c.model != "SIMPLE_PINHOLE") {
      cam.model = CameraModel::kRadTan;
      cam.radtan = {p[3], c.model == "RADIAL" ? p[4] : 0.0, 0, 0, 0};
    }
  } else if (c.model == "PINHOLE" || c.model == "OPENCV" || c.model == "FULL_OPENCV" ||
             c.model == "FOV") {
    cam.fx = p[0];
    cam.fy = p[1];
    cam.cx = p[2];
    cam.cy = p[3];
    if (c.model == "OPENCV" || c.model == "FULL_OPENCV") {
      if (c.model == "FULL_OPENCV" && (p[9] != 0 || p[10] != 0 || p[11] != 0))
        throw InputError(where + ": rational distortion (k4, k5, k6 not 0) is not supported");
      cam.model = CameraModel::kRadTan;
      cam.radtan = {p[4], p[5], p[6], p[7], c.model == "FULL_OPENCV" ? p[8] : 0.0};
    } else if (c.model == "FOV") {
      cam.model = CameraModel::kFov;
      cam.w = p[4];
    }
  } else {
    throw InputError(where + ": camera model " + c.model +
                     " is not supported (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, "
                     "FULL_OPENCV without k4..k6, FOV)");
  }
  cam.cx -= 0.5;  // COLMAP's pixel centres are at half-integers, OpenCV's at integers
  cam.cy -= 0.5;
  try {
    cam.Check();
  } catch (const OptionError& e) {
    throw InputError(where + ": " + e.what());
  }
  return cam;
}

ColmapCamera cameraToColmap(const Camera& cam, uint32_t id) {
  ColmapCamera c;
  c.id = id;
  c.width = static_cast<uint64_t>(cam.width);
  c.height = static_cast<uint64_t>(cam.height);
  c.params = {cam.fx, cam.fy, cam.cx + 0.5, cam.cy + 0.5};
  switch (cam.model) {
    case CameraModel::kPinhole:
      c.model = "PINHOLE";
      break;
    case CameraModel::kRadTan: {
      const auto& [k1, k2, p1, p2, k3] = cam.radtan;
      c.model = k3 == 0 ? "OPENCV" : "FULL_OPENCV";
      c.params.insert(c.params.end(), {k1, k2, p1, p2});
      if (k3 != 0) c.params.insert(c.params.end(), {k3, 0, 0, 0});
      break;
    }
    case CameraModel::kFov:
      c.model = "FOV";
      c.params.push_back(cam.w);
      break;
  }
  return c;
}

}  // namespace semloc
