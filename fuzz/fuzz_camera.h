#pragma once
// The camera calibration fuzz targets' one body (camera_json, camera_yaml): the input as a file
// of the given name, loaded by loadCamera (which picks the format by extension), then the
// camera used (unproject, project, scaled).
#include "fuzz_input.h"
#include "semloc/camera/camera.h"

namespace semloc::fuzz {

inline int fuzzCameraFile(const uint8_t* data, size_t size, const char* name) {
  const auto path = writeInput(data, size, name);
  expectCleanErrors([&] {
    const Camera c = loadCamera(path);
    c.unproject(Eigen::Vector2d(c.cx + 3, c.cy - 2));
    c.project(Eigen::Vector3d(0.1, -0.2, 1.0));
    c.scaled(c.width / 2 + 1, c.height / 2 + 1);
  });
  return 0;
}

}  // namespace semloc::fuzz
