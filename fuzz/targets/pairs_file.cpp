// Fuzz target: a pairs file (relpose --pairs; hloc's pairs text, "image_a image_b" a line).
#include "semloc/io/pairs_file.h"

#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "pairs.txt");
  semloc::fuzz::expectCleanErrors([&] {
    for (const auto& [a, b] : semloc::readPairs(path))
      if (a.empty() || b.empty()) __builtin_trap();  // a pair names two images
  });
  return 0;
}
