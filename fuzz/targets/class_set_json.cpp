// Fuzz target: a class-set JSON file (--classes).
#include <nlohmann/json.hpp>

#include "fuzz_input.h"
#include "semloc/semantic/classes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "classes.json");
  semloc::fuzz::expectCleanErrors([&] {
    const semloc::ClassSet set = semloc::loadClassSet(path);
    set.staticMask();
    semloc::ClassSet::fromJson(set.toJson(), "round trip");
  });
  return 0;
}
