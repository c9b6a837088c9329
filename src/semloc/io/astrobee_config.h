#pragma once

#include <filesystem>
#include <string>

#include "semloc/camera/camera.h"
#include "semloc/geometry/pose.h"

namespace semloc {

// One camera of an Astrobee robot config (astrobee/config/robots/<robot>.config, Lua):
// `robot_camera_calibrations.<name>` (intrinsic_matrix, distortion_coeff: one number = the FOV
// model's w, four = radtan k1 k2 p1 p2) and `robot_geometry.<name>_transform` (the camera's pose
// in the robot body frame, transform(vec3(x, y, z), quat4(qx, qy, qz, qw)); sums such as
// 0.1157+0.002 are evaluated).
struct AstrobeeRobotCamera {
  Camera camera;                           // image size 0 x 0: the config does not hold it
  Rigid3 T_body_cam = Rigid3::Identity();  // camera-to-body
  bool has_transform = false;
};

// Reads camera `name` ("nav_cam", "dock_cam", ...) of a robot config. Throws InputError naming
// the file and the missing or malformed entry.
AstrobeeRobotCamera loadAstrobeeRobotCamera(const std::filesystem::path& path,
                                            const std::string& name = "nav_cam");

}  // namespace semloc
