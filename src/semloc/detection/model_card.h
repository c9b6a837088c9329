#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "semloc/semantic/classes.h"

namespace semloc {

// How a detector's network output is decoded (docs/ARCHITECTURE.md, "Detection").
enum class DecoderFamily {
  // FastestDet: one [1, 5 + C, H, W] map; per cell objectness, tanh centre offsets, sigmoid
  // width/height (fractions of the image), C class scores; score = obj^0.6 * max(class)^0.4.
  kFastestDet,
  // Single-stage rows (the YOLOv5 / YOLOv8 export layout): [1, N, 4 (+1) + C] (or transposed
  // [1, 4 (+1) + C, N]) rows cx, cy, w, h in input pixels, [objectness], C class scores in [0, 1];
  // score = objectness * max(class) (or max(class) without objectness).
  kSingleStageRows,
};
const char* decoderFamilyName(DecoderFamily f);

// How the image becomes the network input.
struct InputSpec {
  int width = 0, height = 0;       // the network's input size (fixed)
  bool letterbox = false;          // false: stretch to width x height; true: keep aspect, pad
  float pad_value = 114;           // letterbox border (0..255)
  bool rgb = false;                // channel order fed to the network (images are read as BGR)
  double scale = 1.0 / 255.0;      // multiplies the 8-bit values (after mean subtraction)
  double mean = 0;                 // subtracted from every 8-bit value
  bool area_interpolation = true;  // INTER_AREA when shrinking (else INTER_LINEAR)
};

// The model card: a JSON file beside the model (<model stem>.json) saying how to run and decode
// it, and what its classes are (names, ids in output order, which are long-term static).
struct ModelCard {
  std::filesystem::path source;  // the card file (for messages)
  std::string name;
  DecoderFamily decoder = DecoderFamily::kFastestDet;
  InputSpec input;
  // The output shape the card promises (the model's first output); checked on load.
  std::vector<int> output_shape;
  bool objectness = true;   // kSingleStageRows: rows carry an objectness column
  bool transposed = false;  // kSingleStageRows: [1, attributes, N] instead of [1, N, attributes]
  // The model's minimum score of a kept box ("score"; a detector's --score overrides it).
  float score = 0.5f;
  ClassSet classes;  // ids 0..C-1 in output order

  // Attributes per cell / row the decoder reads: 5 + C (FastestDet), 4 (+1) + C (rows).
  int attributes() const;
  // Throws InputError (naming the card) when the card is inconsistent in itself.
  void Check() const;
};

ModelCard modelCardFromJson(const nlohmann::json& j, const std::filesystem::path& source);
ModelCard loadModelCard(const std::filesystem::path& path);

// The card of a model: `explicit_card` when given, else <model stem>.json beside the model, else
// $SEMLOC_MODELS/<model stem>.json. Throws InputError naming the model when none exists.
std::filesystem::path findModelCard(const std::filesystem::path& model,
                                    const std::optional<std::filesystem::path>& explicit_card);

// A model file by explicit path; a bare name that is not a file is looked up in $SEMLOC_MODELS.
// Throws InputError naming the path when it does not exist.
std::filesystem::path resolveModelPath(const std::filesystem::path& model);

}  // namespace semloc
