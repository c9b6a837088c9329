// Fuzz target: semloc's camera calibration JSON, then the camera used (project, unproject).
#include "fuzz_camera.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return semloc::fuzz::fuzzCameraFile(data, size, "camera.json");
}
