#pragma once

#include <filesystem>

namespace semloc::test {

// Writes a small synthetic two-view data set into `dir`: a corner of two textured walls seen
// from six known poses (pinhole 640x480), with semantic objects painted on the walls (a vent, a
// light, a handrail: static) and a richly textured cargo bag (movable) that moves 0.5 m between
// odd and even frames. Files: images/<i>.png, poses.txt ("name tx ty tz qx qy qz qw"),
// detections.json (keyed by image name), camera.json, pairs.txt (five pairs with a baseline and
// one rotation-only pair). Textures come from the real ISS images when ../shared is present,
// otherwise from seeded noise.
void writeSyntheticPairs(const std::filesystem::path& dir);

}  // namespace semloc::test
