#include "semloc/camera/camera.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/json_number.h"

namespace semloc {

std::string cameraModelName(CameraModel model) {
  switch (model) {
    case CameraModel::kPinhole:
      return "pinhole";
    case CameraModel::kRadTan:
      return "radtan";
    case CameraModel::kFov:
      return "fov";
  }
  return "unknown";
}

CameraModel cameraModelFromName(const std::string& name) {
  if (name == "pinhole") return CameraModel::kPinhole;
  if (name == "radtan" || name == "opencv" || name == "radial-tangential")
    return CameraModel::kRadTan;
  if (name == "fov") return CameraModel::kFov;
  throw InputError("unknown camera model '" + name + "' (expected pinhole, radtan or fov)");
}

namespace {

// FOV model on the radius: r_d = atan(2 r_u tan(w/2)) / w.
double fovFactor(double r_u, double w) {
  if (r_u < 1e-12) return 2.0 * std::tan(w / 2) / w;  // limit r_d / r_u as r_u -> 0
  return std::atan(2.0 * r_u * std::tan(w / 2)) / (w * r_u);
}

// Inverse: r_u = tan(r_d w) / (2 tan(w/2)).
double fovInverseFactor(double r_d, double w) {
  if (r_d < 1e-12) return w / (2.0 * std::tan(w / 2));
  return std::tan(r_d * w) / (2.0 * std::tan(w / 2) * r_d);
}

}  // namespace

Eigen::Vector2d Camera::distort(const Eigen::Vector2d& u) const {
  switch (model) {
    case CameraModel::kPinhole:
      return u;
    case CameraModel::kFov: {
      if (w == 0) return u;
      return u * fovFactor(u.norm(), w);
    }
    case CameraModel::kRadTan: {
      const auto& [k1, k2, p1, p2, k3] = radtan;
      const double x = u.x(), y = u.y();
      const double r2 = x * x + y * y;
      const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
      return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
              y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
    }
  }
  return u;
}

Eigen::Vector2d Camera::undistort(const Eigen::Vector2d& d) const {
  switch (model) {
    case CameraModel::kPinhole:
      return d;
    case CameraModel::kFov: {
      if (w == 0) return d;
      return d * fovInverseFactor(d.norm(), w);
    }
    case CameraModel::kRadTan: {
      // Newton iterations on distort(u) = d with a numeric Jacobian; converges in a few steps
      // for any physically plausible distortion.
      Eigen::Vector2d u = d;
      for (int it = 0; it < 50; ++it) {
        const Eigen::Vector2d r = distort(u) - d;
        if (r.squaredNorm() < 1e-30) break;
        const double h = 1e-7;
        Eigen::Matrix2d J;
        J.col(0) =
            (distort(u + Eigen::Vector2d(h, 0)) - distort(u - Eigen::Vector2d(h, 0))) / (2 * h);
        J.col(1) =
            (distort(u + Eigen::Vector2d(0, h)) - distort(u - Eigen::Vector2d(0, h))) / (2 * h);
        u -= J.inverse() * r;
      }
      return u;
    }
  }
  return d;
}

Eigen::Vector2d Camera::pixelToNormalized(const Eigen::Vector2d& pixel) const {
  return undistort({(pixel.x() - cx) / fx, (pixel.y() - cy) / fy});
}

Eigen::Vector2d Camera::normalizedToPixel(const Eigen::Vector2d& normalized) const {
  const Eigen::Vector2d d = distort(normalized);
  return {fx * d.x() + cx, fy * d.y() + cy};
}

Eigen::Vector2d Camera::project(const Eigen::Vector3d& p) const {
  return normalizedToPixel(p.head<2>() / p.z());
}

Eigen::Vector3d Camera::unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d n = pixelToNormalized(pixel);
  return {n.x(), n.y(), 1.0};
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Camera Camera::scaled(int new_width, int new_height) const {
  Camera c = *this;
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  c.width = new_width;
  c.height = new_height;
  c.fx *= sx;
  c.fy *= sy;
  // Pixel centres at integers: the continuous image edge is at -0.5.
  c.cx = (cx + 0.5) * sx - 0.5;
  c.cy = (cy + 0.5) * sy - 0.5;
  return c;
}

Camera Camera::pinhole() const {
  Camera c = *this;
  c.model = CameraModel::kPinhole;
  c.radtan = {};
  c.w = 0;
  return c;
}

void Camera::Check() const {
  require(width > 0 && height > 0, "camera: width and height must be positive");
  for (double v : {fx, fy, cx, cy, w})
    require(std::isfinite(v), "camera: parameters must be finite");
  for (double v : radtan) require(std::isfinite(v), "camera: distortion must be finite");
  require(fx > 0 && fy > 0, "camera: focal lengths must be positive");
  if (model == CameraModel::kFov)
    require(w >= 0 && w < M_PI, "camera: FOV parameter w must be in [0, pi)");
}

Camera Camera::astrobeeNavCam() {
  Camera c;
  c.model = CameraModel::kFov;
  c.width = 1280;
  c.height = 960;
  c.fx = 608.8073;
  c.fy = 607.61439;
  c.cx = 632.53684;
  c.cy = 549.08386;
  c.w = 0.998693;
  return c;
}

nlohmann::json cameraToJson(const Camera& c) {
  nlohmann::json j = {{"model", cameraModelName(c.model)},
                      {"width", c.width},
                      {"height", c.height},
                      {"fx", c.fx},
                      {"fy", c.fy},
                      {"cx", c.cx},
                      {"cy", c.cy}};
  if (c.model == CameraModel::kRadTan) j["distortion"] = c.radtan;
  if (c.model == CameraModel::kFov) j["w"] = c.w;
  return j;
}

namespace {

// The widest image side a camera file may give (the image itself is limited to 64 Mpx).
constexpr int kMaxCameraSide = 1 << 16;

}  // namespace

Camera cameraFromJson(const nlohmann::json& j, const std::string& source) {
  Camera c;
  try {
    c.model = cameraModelFromName(j.at("model").get<std::string>());
    c.width = jsonInt(j.at("width"), "width", 1, kMaxCameraSide);
    c.height = jsonInt(j.at("height"), "height", 1, kMaxCameraSide);
    c.fx = j.at("fx").get<double>();
    c.fy = j.at("fy").get<double>();
    c.cx = j.at("cx").get<double>();
    c.cy = j.at("cy").get<double>();
    if (c.model == CameraModel::kRadTan) {
      const auto d = j.at("distortion").get<std::vector<double>>();
      if (d.size() > 5 || d.size() < 4)
        throw InputError("distortion needs 4 or 5 coefficients (k1 k2 p1 p2 [k3])");
      std::copy(d.begin(), d.end(), c.radtan.begin());
    }
    if (c.model == CameraModel::kFov) c.w = j.at("w").get<double>();
    c.Check();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": invalid camera: " + e.what());
  } catch (const std::exception& e) {
    throw InputError(source + ": invalid camera: " + e.what());
  }
  return c;
}

namespace {

nlohmann::json yamlToJson(const YAML::Node& node) {
  if (node.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : node) j[kv.first.as<std::string>()] = yamlToJson(kv.second);
    return j;
  }
  if (node.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : node) j.push_back(yamlToJson(v));
    return j;
  }
  if (node.IsScalar()) {
    const std::string s = node.as<std::string>();
    try {
      size_t pos = 0;
      const long long i = std::stoll(s, &pos);
      if (pos == s.size()) return i;
    } catch (...) {
    }
    try {
      size_t pos = 0;
      const double d = std::stod(s, &pos);
      if (pos == s.size()) return d;
    } catch (...) {
    }
    return s;
  }
  return nullptr;
}

}  // namespace

Camera loadCamera(const std::filesystem::path& path) {
  const std::string text = readFile(path);
  const std::string ext = path.extension().string();
  nlohmann::json j;
  if (ext == ".yaml" || ext == ".yml") {
    try {
      j = yamlToJson(YAML::Load(text));
    } catch (const YAML::Exception& e) {
      throw InputError(path.string() + ": invalid YAML: " + e.what());
    }
  } else if (ext == ".txt") {
    throw InputError(path.string() +
                     ": an Astrobee calibration file needs the image size; "
                     "use loadAstrobeeCalibration");
  } else {
    j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded()) throw InputError(path.string() + ": invalid JSON");
  }
  return cameraFromJson(j, path.string());
}

Camera loadAstrobeeCalibration(const std::filesystem::path& path, int width, int height) {
  std::istringstream in(readFile(path));
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    try {
      size_t pos = 0;
      v.push_back(std::stod(token, &pos));
      if (pos != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      throw InputError(path.string() + ": not a number: '" + token + "'");
    }
  }
  if (v.size() != 4 && v.size() != 5)
    throw InputError(path.string() + ": expected 'fx fy cx cy [w]', got " +
                     std::to_string(v.size()) + " numbers");
  Camera c;
  c.model = v.size() == 5 ? CameraModel::kFov : CameraModel::kPinhole;
  c.width = width;
  c.height = height;
  c.fx = v[0];
  c.fy = v[1];
  c.cx = v[2];
  c.cy = v[3];
  if (v.size() == 5) c.w = v[4];
  try {
    c.Check();
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  return c;
}

void saveCamera(const std::filesystem::path& path, const Camera& camera) {
  writeFileAtomic(path, cameraToJson(camera).dump(2) + "\n");
}

}  // namespace semloc
