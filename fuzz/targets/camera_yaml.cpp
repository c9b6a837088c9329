// Fuzz target: semloc's camera calibration YAML, then the camera used (project, unproject).
#include "fuzz_input.h"
#include "semloc/camera/camera.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "camera.yaml");
  semloc::fuzz::expectCleanErrors([&] {
    const semloc::Camera c = semloc::loadCamera(path);
    c.unproject(Eigen::Vector2d(c.cx + 3, c.cy - 2));
    c.project(Eigen::Vector3d(0.1, -0.2, 1.0));
    c.scaled(c.width / 2 + 1, c.height / 2 + 1);
  });
  return 0;
}
