// Fuzz target: a whole map file as it lies on disk (envelope, checksum, payload). Mutations
// mostly stop at the checksum; map_payload reaches the payload parser.
#include "semloc/map/map_file.h"

#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  semloc::fuzz::expectCleanErrors([&] {
    const semloc::SparseMap map =
        semloc::parseMap(std::string(semloc::fuzz::asText(data, size)), "fuzz.map");
    semloc::parseMap(semloc::serializeMap(map), "round trip");
  });
  return 0;
}
