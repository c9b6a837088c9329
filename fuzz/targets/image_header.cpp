// Fuzz target: an image file. semloc's own PNG/JPEG header reader (the size limit is checked
// before decoding) on every input, then the whole load (util/image_codec: libpng, libjpeg) when
// the header or the format leaves the image small.
#include "fuzz_input.h"
#include "semloc/io/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto header = semloc::encodedImageSize(semloc::fuzz::asText(data, size));
  if (header && static_cast<int64_t>(header->width) * header->height > 512 * 512) return 0;
  const auto path = semloc::fuzz::writeInput(data, size, "image.png");
  semloc::fuzz::expectCleanErrors([&] { semloc::loadGray(path); });
  return 0;
}
