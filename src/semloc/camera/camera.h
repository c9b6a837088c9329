#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace semloc {

// Camera models. Pixel convention: OpenCV's, pixel centres at integer coordinates, x right,
// y down; camera frame: x right, y down, z forward (optical axis).
enum class CameraModel {
  kPinhole,  // fx fy cx cy
  kRadTan,   // fx fy cx cy + OpenCV's k1 k2 p1 p2 k3
  kFov,      // fx fy cx cy + w (Devernay-Faugeras field-of-view model, Astrobee nav_cam)
};

std::string cameraModelName(CameraModel model);
CameraModel cameraModelFromName(const std::string& name);  // throws InputError

struct Camera {
  CameraModel model = CameraModel::kPinhole;
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> radtan{};  // k1 k2 p1 p2 k3 (kRadTan only)
  double w = 0;                    // FOV parameter in radians (kFov only)

  // Projects a point in the camera frame (z > 0) to pixels.
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const;
  // Pixel -> ray (x, y, 1) in the camera frame.
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel) const;

  // Normalised undistorted (x/z, y/z) <-> normalised distorted coordinates.
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted) const;
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted) const;

  // Pixel -> normalised undistorted coordinates.
  Eigen::Vector2d pixelToNormalized(const Eigen::Vector2d& pixel) const;
  Eigen::Vector2d normalizedToPixel(const Eigen::Vector2d& normalized) const;

  Eigen::Matrix3d K() const;
  double meanFocal() const { return 0.5 * (fx + fy); }
  bool hasDistortion() const { return model != CameraModel::kPinhole; }

  // The same camera at another resolution (intrinsics scaled, distortion kept).
  Camera scaled(int new_width, int new_height) const;
  // The pinhole camera with the same intrinsics (what undistorted images use).
  Camera pinhole() const;

  // Throws OptionError unless sizes and parameters are finite and in range.
  void Check() const;

  // Astrobee "bumble" nav_cam: 1280x960, FOV model.
  static Camera astrobeeNavCam();
};

// Camera files. semloc's own format is JSON or YAML with keys
//   model: pinhole | radtan | fov, width, height, fx, fy, cx, cy,
//   distortion: [k1, k2, p1, p2, k3] (radtan), w: <radians> (fov)
// Astrobee dataset calibrations (`distorted_calib.txt`, `undistorted_calib.txt`) hold
// "fx fy cx cy [w]" on one line; their image size comes from the images.
Camera loadCamera(const std::filesystem::path& path);
Camera loadAstrobeeCalibration(const std::filesystem::path& path, int width, int height);
void saveCamera(const std::filesystem::path& path, const Camera& camera);  // JSON, atomic
nlohmann::json cameraToJson(const Camera& camera);
Camera cameraFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace semloc
