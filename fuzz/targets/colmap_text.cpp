// Fuzz target: a COLMAP text model (cameras.txt, images.txt, points3D.txt), map from-colmap's
// input.
#include "fuzz_colmap.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return semloc::fuzz::fuzzColmapModel(data, size, ".txt");
}
