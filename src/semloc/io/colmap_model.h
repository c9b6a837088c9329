#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "semloc/camera/camera.h"

namespace semloc {

// A COLMAP sparse model (cameras, images, points3D), as COLMAP's text and binary files hold it.
// COLMAP's conventions are kept here: pixel coordinates with the centre of the upper-left pixel
// at (0.5, 0.5), image poses world-to-camera (x_cam = R(q) X + t, q = qw qx qy qz).

struct ColmapCamera {
  uint32_t id = 0;
  std::string model;  // COLMAP's name: PINHOLE, SIMPLE_RADIAL, OPENCV, ...
  uint64_t width = 0, height = 0;
  std::vector<double> params;
};

struct ColmapPoint2D {
  double x = 0, y = 0;
  int64_t point3d_id = -1;  // -1: none
};

struct ColmapImage {
  uint32_t id = 0;
  Eigen::Quaterniond q_cam_world = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_cam_world = Eigen::Vector3d::Zero();
  uint32_t camera_id = 0;
  std::string name;  // path relative to the image folder
  std::vector<ColmapPoint2D> points;
};

struct ColmapTrackElement {
  uint32_t image_id = 0;
  uint32_t point2d_idx = 0;
};

struct ColmapPoint3D {
  uint64_t id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::array<uint8_t, 3> rgb{128, 128, 128};
  double error = 0;  // mean reprojection error, pixels
  std::vector<ColmapTrackElement> track;
};

struct ColmapModel {
  std::map<uint32_t, ColmapCamera> cameras;
  std::map<uint32_t, ColmapImage> images;
  std::map<uint64_t, ColmapPoint3D> points;
};

// Number of parameters of a COLMAP camera model by name (every model of COLMAP 3.8); throws
// InputError for an unknown name.
int colmapModelParams(const std::string& model);
// COLMAP's id of a camera model by name (PINHOLE = 1, ...); -1 for an unknown name.
int colmapModelId(const std::string& model);

// Reads a model folder: the text model (cameras.txt, images.txt, points3D.txt) when cameras.txt
// is there, else the binary one (cameras.bin, images.bin, points3D.bin). Throws InputError naming
// the file and the problem (missing file, truncated or malformed entry, unknown camera model
// id, a reference to a camera, image, point or 2D point that is not there).
ColmapModel readColmapModel(const std::filesystem::path& dir);

// Writes the text model into `dir` (created when missing), each file atomically, all three
// formatted before the first is written. Throws InputError.
void writeColmapText(const std::filesystem::path& dir, const ColmapModel& model);
// Writes the binary model (COLMAP's little-endian layout) the same way.
void writeColmapBinary(const std::filesystem::path& dir, const ColmapModel& model);

// semloc's camera of a COLMAP camera: SIMPLE_PINHOLE, PINHOLE -> pinhole; SIMPLE_RADIAL, RADIAL,
// OPENCV, FULL_OPENCV (k4 = k5 = k6 = 0) -> radtan; FOV -> fov. Other models are refused with an
// InputError naming the model and `source`.
Camera cameraFromColmap(const ColmapCamera& camera, const std::string& source);
// The COLMAP camera of semloc's: pinhole -> PINHOLE, radtan -> OPENCV (FULL_OPENCV when k3 != 0),
// fov -> FOV.
ColmapCamera cameraToColmap(const Camera& camera, uint32_t id);

}  // namespace semloc
