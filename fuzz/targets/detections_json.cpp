// Fuzz target: a detections JSON file (semloc's format, docs/ARCHITECTURE.md), then what the
// pipeline does with it: boxes clipped to an image and rasterised into a mask.
#include "fuzz_input.h"
#include "semloc/semantic/detections.h"
#include "semloc/semantic/labels.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "detections.json");
  semloc::fuzz::expectCleanErrors([&] {
    const semloc::DetectionSet set = semloc::loadDetections(path);
    for (const auto& [key, dets] : set.images) {
      const auto clipped = semloc::clipDetections(dets, cv::Size(64, 48), key);
      semloc::maskFromDetections(clipped, cv::Size(64, 48), set.classes.staticMask());
      semloc::labelsAt(cv::Point2f(10, 10), clipped);
    }
    semloc::detectionsToJson(set);
  });
  return 0;
}
