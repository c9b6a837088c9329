// Fuzz target: an Astrobee sparse map file (size-prefixed protobuf messages: header, frames,
// landmarks, DBoW2 vocabulary), read, written back and read again.
#include "fuzz_input.h"
#include "semloc/io/astrobee_map_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "fuzz_astrobee.map");
  semloc::fuzz::expectCleanErrors([&] {
    const semloc::AstrobeeMap m = semloc::readAstrobeeMap(path);
    const auto again = semloc::fuzz::scratchDir() / "fuzz_astrobee_again.map";
    semloc::writeAstrobeeMap(again, m);
    semloc::readAstrobeeMap(again);
  });
  return 0;
}
