// Fuzz target: the payload of a map file (the MapData message). The harness seals the mutated
// payload in a valid envelope with its checksum recomputed (FNV-1a 64, as map_file.cpp), so every
// input reaches the payload parser and the map's validation (loaded whole and with only the
// keypoints that have landmarks); a map that parses must also survive a save/load round trip,
// answer a retrieval query and convert to an Astrobee map (or be refused with an InputError:
// features Astrobee's tools do not read).
#include "fuzz_input.h"
#include "semloc/map/astrobee_map.h"
#include "semloc/map/map.pb.h"
#include "semloc/map/map_file.h"
#include "semloc/map/map_stream.h"  // fnv1a64, the envelope's checksum

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  semloc::proto::MapFile f;
  f.set_magic("semloc-map");
  f.set_version(semloc::kMapFormatVersion);
  f.set_kind("map");
  f.set_payload(std::string(semloc::fuzz::asText(data, size)));
  f.set_checksum(semloc::fnv1a64(f.payload().data(), f.payload().size()));
  const std::string bytes = f.SerializeAsString();
  semloc::fuzz::expectCleanErrors([&] {
    semloc::MapLoadOptions compact;
    compact.landmark_keypoints_only =
        true;  // what `semloc localize` loads: renumbered observations
    semloc::parseMap(bytes, "fuzz.map", compact);
    const semloc::SparseMap map = semloc::parseMap(bytes, "fuzz.map");
    semloc::parseMap(semloc::serializeMap(map), "round trip");
    if (!map.frames.empty() && !map.vocabulary.empty())
      map.queryFrames(map.frames.front().descriptors, 2);
    semloc::mapToAstrobee(map, "fuzz.map");
  });
  return 0;
}
