// Fuzz target: one YOLO label file (`class cx cy w h` normalised, one box a line), as read from
// a labels/ folder, then clipped to the image as relpose does.
#include "fuzz_input.h"
#include "semloc/semantic/detections.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "labels.txt");
  static const semloc::ClassSet classes = semloc::ClassSet::defaultIss();
  semloc::fuzz::expectCleanErrors([&] {
    const auto dets = semloc::readYoloLabels(path, cv::Size(64, 48), classes);
    semloc::clipDetections(dets, cv::Size(64, 48), "labels.txt");
  });
  return 0;
}
