// Fuzz target: a detector's model card (<model stem>.json: decoder, input, output shape,
// classes), then what the detector asks of a loaded card.
#include "fuzz_input.h"
#include "semloc/detection/model_card.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = semloc::fuzz::writeInput(data, size, "card.json");
  semloc::fuzz::expectCleanErrors([&] {
    const semloc::ModelCard card = semloc::loadModelCard(path);
    card.attributes();
    card.classes.staticMask();
    semloc::decoderFamilyName(card.decoder);
  });
  return 0;
}
