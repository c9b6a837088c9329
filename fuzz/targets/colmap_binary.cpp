// Fuzz target: a COLMAP binary model (cameras.bin, images.bin, points3D.bin), map from-colmap's
// input.
#include "fuzz_colmap.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return semloc::fuzz::fuzzColmapModel(data, size, ".bin");
}
