// Fuzz target: a per-image pose file (`name tx ty tz qx qy qz qw`), read directly and through
// the pose lookup.
#include "fuzz_input.h"
#include "semloc/io/pose_lookup.h"
#include "semloc/io/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "poses.txt");
  semloc::fuzz::expectCleanErrors([&] {
    const auto poses = semloc::readNamedPoses(path);
    semloc::PoseLookupOptions o;
    o.index_bare_pose_names = true;
    const semloc::PoseLookup lookup(path, o);
    for (const auto& [name, T] : poses) lookup.find(name);
  });
  return 0;
}
