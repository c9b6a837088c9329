// Fuzz target: a gray.txt image list (`timestamp path`), read directly and added to a pose
// lookup over a fixed trajectory.
#include "fuzz_input.h"
#include "semloc/io/pose_lookup.h"
#include "semloc/io/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto trajectory = [] {
    const char text[] = "1500000000000000000 0 0 0 0 0 0 1\n1500000000100000000 1 0 0 0 0 0 1\n";
    return semloc::fuzz::writeInput(reinterpret_cast<const uint8_t*>(text), sizeof(text) - 1,
                                    "gray_traj.txt");
  }();
  const auto path = semloc::fuzz::writeInput(data, size, "gray.txt");
  semloc::fuzz::expectCleanErrors([&] {
    const auto list = semloc::readImageList(path);
    semloc::PoseLookupOptions o;
    o.interpolate = true;
    semloc::PoseLookup lookup(trajectory, o);
    lookup.addImageList(path);
    for (const auto& [t, name] : list) lookup.find(name);
  });
  return 0;
}
