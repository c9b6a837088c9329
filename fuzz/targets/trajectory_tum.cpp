// Fuzz target: a TUM trajectory (`timestamp tx ty tz qx qy qz qw`), read directly and through
// the pose lookup relpose and eval use (exact and interpolated times).
#include "fuzz_input.h"
#include "semloc/io/pose_lookup.h"
#include "semloc/io/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "trajectory.txt");
  semloc::fuzz::expectCleanErrors([&] {
    const semloc::Trajectory t = semloc::readTrajectory(path);
    semloc::looksLikeTrajectory(path);
    semloc::PoseLookupOptions o;
    o.interpolate = true;
    const semloc::PoseLookup lookup(path, o);
    for (const auto& p : t) {
      lookup.at(p.timestamp_ns);
      lookup.at(p.timestamp_ns + 1);
    }
    lookup.find("1500000000000000000.png");
  });
  return 0;
}
