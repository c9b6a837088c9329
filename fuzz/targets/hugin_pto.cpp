// Fuzz target: a Hugin project (.pto): image lines and control points.
#include "semloc/io/hugin_pto.h"

#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "project.pto");
  semloc::fuzz::expectCleanErrors([&] { semloc::readHuginProject(path); });
  return 0;
}
