// Fuzz target: an Astrobee calibration text file (`fx fy cx cy [w]`,
// distorted_calib.txt / undistorted_calib.txt), then the camera used.
#include "fuzz_input.h"
#include "semloc/camera/camera.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "distorted_calib.txt");
  semloc::fuzz::expectCleanErrors([&] {
    const semloc::Camera c = semloc::loadAstrobeeCalibration(path, 1280, 960);
    c.unproject(Eigen::Vector2d(100, 900));
    c.project(Eigen::Vector3d(0.3, -0.2, 1.0));
  });
  return 0;
}
