#include "semloc/features/extractor.h"

#include <algorithm>
#include <string>

#include "semloc/features/opencv_extractor.h"
#include "semloc/features/surf/dynamic_threshold.h"
#include "semloc/features/surf/surf_extractor.h"
#include "semloc/features/xfeat/xfeat_extractor.h"
#include "semloc/util/error.h"
#include "semloc/util/json_number.h"

namespace semloc {

namespace {

std::string rangeError(const std::string& text) {
  return "dynamic threshold: expected off or MIN:MAX with 0 < MIN <= MAX, got '" + text + "'";
}

}  // namespace

void ExtractorOptions::Check() const {
  const auto names = extractorNames();
  require(std::find(names.begin(), names.end(), name) != names.end(),
          "unknown feature extractor '" + name + "'");
  require(max_features >= 0, "max_features must be >= 0");
  const std::string range = dynamicRangeText(dynamic_min, dynamic_max);
  require(!dynamic() || (dynamic_min > 0 && dynamic_max >= dynamic_min), rangeError(range));
  require(!dynamic() || name == "surf", "dynamic threshold " + range +
                                            ": only the surf extractor has one, not '" + name +
                                            "' (use off)");
  require(!masked_input || name == "xfeat",
          "masked input (the network on the masked image) is for xfeat only, not '" + name + "'");
  require(name != "xfeat" || threshold < 1, "xfeat: threshold (heat-map peak) must be < 1");
}

ExtractorOptions ExtractorOptions::xfeat(int top_k, const std::string& model) {
  ExtractorOptions o;
  o.name = "xfeat";
  o.max_features = top_k;
  o.model = model;
  return o;
}

ExtractorOptions ExtractorOptions::surfDynamic() {
  const surf::DynamicThresholdOptions d;
  ExtractorOptions o;
  o.name = "surf";
  o.dynamic_min = d.min_features;
  o.dynamic_max = d.max_features;
  return o;
}

std::string dynamicRangeText(int min, int max) {
  if (min == 0 && max == 0) return "off";
  return std::to_string(min) + ":" + std::to_string(max);
}

void parseDynamicRange(const std::string& text, int& min, int& max) {
  if (text == "off") {
    min = max = 0;
    return;
  }
  const auto colon = text.find(':');
  int a = 0, b = 0;
  try {
    require(colon != std::string::npos, "");
    size_t na = 0, nb = 0;
    const std::string sa = text.substr(0, colon), sb = text.substr(colon + 1);
    a = std::stoi(sa, &na);
    b = std::stoi(sb, &nb);
    require(na == sa.size() && nb == sb.size(), "");
  } catch (const std::exception&) {
    throw OptionError(rangeError(text));
  }
  require(a > 0 && b >= a, rangeError(text));
  min = a;
  max = b;
}

nlohmann::json ExtractorOptions::toJson() const {
  nlohmann::json j = {{"name", name},
                      {"max_features", max_features},
                      {"threshold", threshold},
                      {"upright", upright},
                      {"extended", extended},
                      {"dynamic_min", dynamic_min},
                      {"dynamic_max", dynamic_max}};
  if (masked_input) j["masked_input"] = true;
  return j;
}

ExtractorOptions ExtractorOptions::fromJson(const nlohmann::json& j) {
  ExtractorOptions o;
  o.name = j.value("name", o.name);
  o.max_features = jsonIntOr(j, "max_features", o.max_features, "max_features");
  o.threshold = j.value("threshold", o.threshold);
  o.upright = j.value("upright", o.upright);
  o.extended = j.value("extended", o.extended);
  o.dynamic_min = jsonIntOr(j, "dynamic_min", o.dynamic_min, "dynamic_min");
  o.dynamic_max = jsonIntOr(j, "dynamic_max", o.dynamic_max, "dynamic_max");
  o.masked_input = j.value("masked_input", o.masked_input);
  o.Check();
  return o;
}

std::vector<std::string> extractorNames() { return {"sift", "orb", "akaze", "surf", "xfeat"}; }

std::vector<Features> FeatureExtractor::extractEach(const cv::Mat& gray,
                                                    const std::vector<cv::Mat>& masks) const {
  std::vector<Features> out;
  out.reserve(masks.size());
  for (const auto& mask : masks) out.push_back(extract(gray, mask));
  return out;
}

std::unique_ptr<FeatureExtractor> createExtractor(const ExtractorOptions& options) {
  options.Check();
  if (options.name == "surf") return std::make_unique<SurfExtractor>(options);
  if (options.name == "xfeat") return std::make_unique<XFeatExtractor>(options);
  return std::make_unique<OpenCvExtractor>(options);
}

}  // namespace semloc
