#include "semloc/features/extractor.h"

#include <algorithm>

#include "semloc/features/opencv_extractor.h"
#include "semloc/features/surf/surf_extractor.h"
#include "semloc/util/error.h"

namespace semloc {

void ExtractorOptions::Check() const {
  const auto names = extractorNames();
  require(std::find(names.begin(), names.end(), name) != names.end(),
          "unknown feature extractor '" + name + "'");
  require(max_features >= 0, "max_features must be >= 0");
  require(dynamic_min >= 0 && dynamic_max >= 0, "dynamic threshold bounds must be >= 0");
  require(dynamic_min == 0 || dynamic_max >= dynamic_min, "dynamic threshold needs MIN <= MAX");
}

nlohmann::json ExtractorOptions::toJson() const {
  return {{"name", name},
          {"max_features", max_features},
          {"threshold", threshold},
          {"upright", upright},
          {"extended", extended},
          {"dynamic_min", dynamic_min},
          {"dynamic_max", dynamic_max}};
}

ExtractorOptions ExtractorOptions::fromJson(const nlohmann::json& j) {
  ExtractorOptions o;
  o.name = j.value("name", o.name);
  o.max_features = j.value("max_features", o.max_features);
  o.threshold = j.value("threshold", o.threshold);
  o.upright = j.value("upright", o.upright);
  o.extended = j.value("extended", o.extended);
  o.dynamic_min = j.value("dynamic_min", o.dynamic_min);
  o.dynamic_max = j.value("dynamic_max", o.dynamic_max);
  o.Check();
  return o;
}

std::vector<std::string> extractorNames() { return {"sift", "orb", "akaze", "surf"}; }

std::unique_ptr<FeatureExtractor> createExtractor(const ExtractorOptions& options) {
  options.Check();
  if (options.name == "surf") return std::make_unique<SurfExtractor>(options);
  return std::make_unique<OpenCvExtractor>(options);
}

}  // namespace semloc
