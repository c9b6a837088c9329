// Fuzz target: an image file. semloc's own PNG/JPEG header reader on every input, the codec
// (util/image_codec: libpng, libjpeg) in both colour modes with a small pixel limit, and the
// whole load (loadGray, which checks the size limit before decoding) when the image is small.
#include "fuzz_input.h"
#include "semloc/io/image.h"
#include "semloc/util/image_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes = semloc::fuzz::asText(data, size);
  (void)semloc::encodedImageSize(bytes);
  constexpr int64_t kSmall = 512 * 512;  // keeps the executions fast
  cv::Size refused;
  const cv::Mat gray = semloc::decodeImage(bytes, semloc::DecodeColor::kGray, kSmall, &refused);
  (void)semloc::decodeImage(bytes, semloc::DecodeColor::kAny, kSmall);
  if (refused.width > 0) return 0;
  const auto path = semloc::fuzz::writeInput(data, size, "image.png");
  semloc::fuzz::expectCleanErrors([&] { semloc::loadGray(path); });
  return 0;
}
