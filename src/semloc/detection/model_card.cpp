#include "semloc/detection/model_card.h"

#include <climits>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "semloc/util/json_number.h"

namespace semloc {

namespace fs = std::filesystem;

const char* decoderFamilyName(DecoderFamily f) {
  return f == DecoderFamily::kFastestDet ? "fastestdet" : "single-stage-rows";
}

int ModelCard::attributes() const {
  const int c = static_cast<int>(classes.size());
  if (decoder == DecoderFamily::kFastestDet) return 5 + c;
  return (objectness ? 5 : 4) + c;
}

void ModelCard::Check() const {
  const std::string src = source.string();
  if (input.width <= 0 || input.height <= 0 || input.width > 4096 || input.height > 4096)
    throw InputError(src + ": input width/height must be in [1, 4096]");
  if (!(input.scale > 0)) throw InputError(src + ": input scale must be > 0");
  if (!(score >= 0 && score <= 1)) throw InputError(src + ": score must be in [0, 1]");
  if (classes.empty()) throw InputError(src + ": no classes");
  for (size_t i = 0; i < classes.size(); ++i)
    if (!classes.findById(static_cast<int>(i)))
      throw InputError(src + ": class ids must be 0.." + std::to_string(classes.size() - 1) +
                       " (output order); id " + std::to_string(i) + " is missing");
  if (output_shape.empty()) return;
  const int a = attributes();
  const auto& s = output_shape;
  if (decoder == DecoderFamily::kFastestDet) {
    if (s.size() != 4 || s[0] != 1 || s[1] != a)
      throw InputError(src + ": a fastestdet output is [1, 5 + classes = " + std::to_string(a) +
                       ", H, W]");
  } else if (s.size() != 3 || s[0] != 1 || s[transposed ? 1 : 2] != a) {
    throw InputError(src + ": a single-stage-rows output is [1, N, " + std::to_string(a) +
                     "] (transposed: [1, " + std::to_string(a) + ", N])");
  }
}

namespace {

ClassSet cardClasses(const nlohmann::json& j, const std::string& src) {
  // "classes": ["person", ...] (or class objects), "static": ["tvmonitor", ...].
  ClassSet named = ClassSet::fromJson(j.at("classes"), src);
  if (!j.contains("static")) return named;
  std::vector<SemanticClass> out = named.classes();
  for (const auto& s : j.at("static")) {
    const std::string n = s.get<std::string>();
    bool found = false;
    for (auto& c : out)
      if (c.name == n) found = c.is_static = true;
    if (!found) throw InputError(src + ": static class '" + n + "' is not among the classes");
  }
  return ClassSet(std::move(out));
}

DecoderFamily decoderFromName(const std::string& n, const std::string& src) {
  if (n == "fastestdet") return DecoderFamily::kFastestDet;
  if (n == "single-stage-rows") return DecoderFamily::kSingleStageRows;
  throw InputError(src + ": unknown decoder '" + n + "' (fastestdet | single-stage-rows)");
}

InputSpec inputSpec(const nlohmann::json& in, const std::string& src) {
  InputSpec s;
  // Integers through jsonInt and the border checked before its cast to float: nlohmann's
  // get<int>() / get<float>() cast 1e20 unchecked (undefined behaviour; seen while writing the
  // model_card_json fuzz target).
  s.width = jsonInt(in.at("width"), src + ": input width", 1, 4096);
  s.height = jsonInt(in.at("height"), src + ": input height", 1, 4096);
  const std::string resize = in.value("resize", "stretch");
  if (resize != "stretch" && resize != "letterbox")
    throw InputError(src + ": input resize must be stretch | letterbox");
  s.letterbox = resize == "letterbox";
  const double pad = in.value("pad_value", double{s.pad_value});
  if (!(pad >= 0 && pad <= 255)) throw InputError(src + ": input pad_value must be in [0, 255]");
  s.pad_value = static_cast<float>(pad);
  const std::string color = in.value("color", "bgr");
  if (color != "bgr" && color != "rgb") throw InputError(src + ": input color must be bgr | rgb");
  s.rgb = color == "rgb";
  s.scale = in.value("scale", s.scale);
  s.mean = in.value("mean", s.mean);
  const std::string interp = in.value("interpolation", "area");
  if (interp != "area" && interp != "linear")
    throw InputError(src + ": input interpolation must be area | linear");
  s.area_interpolation = interp == "area";
  return s;
}

}  // namespace

ModelCard modelCardFromJson(const nlohmann::json& j, const fs::path& source) {
  const std::string src = source.string();
  ModelCard c;
  c.source = source;
  try {
    if (!j.is_object()) throw InputError(src + ": a model card is a JSON object");
    c.name = j.value("name", source.stem().string());
    c.decoder = decoderFromName(j.at("decoder").get<std::string>(), src);
    c.input = inputSpec(j.at("input"), src);
    c.score = j.value("score", c.score);
    if (j.contains("output")) {
      const auto& o = j.at("output");
      if (o.contains("shape")) {
        if (!o.at("shape").is_array()) throw InputError(src + ": output shape must be an array");
        for (const auto& d : o.at("shape"))
          c.output_shape.push_back(jsonInt(d, src + ": output shape", 1, INT_MAX));
      }
      c.objectness = o.value("objectness", c.objectness);
      c.transposed = o.value("transposed", c.transposed);
    }
    c.classes = cardClasses(j, src);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(src + ": " + e.what());
  }
  c.Check();
  return c;
}

ModelCard loadModelCard(const fs::path& path) {
  const auto j = nlohmann::json::parse(readFile(path), nullptr, false);
  if (j.is_discarded()) throw InputError(path.string() + ": invalid JSON");
  return modelCardFromJson(j, path);
}

fs::path findModelCard(const fs::path& model, const std::optional<fs::path>& explicit_card) {
  if (explicit_card) return *explicit_card;
  fs::path beside = model;
  beside.replace_extension(".json");
  if (fs::is_regular_file(beside)) return beside;
  if (const char* dir = std::getenv("SEMLOC_MODELS")) {
    const fs::path p = fs::path(dir) / beside.filename();
    if (fs::is_regular_file(p)) return p;
  }
  throw InputError(model.string() + ": no model card (" + beside.filename().string() +
                   " beside the model or in $SEMLOC_MODELS; or give --card)");
}

fs::path resolveModelPath(const fs::path& model) {
  if (fs::is_regular_file(model)) return model;
  const char* dir = std::getenv("SEMLOC_MODELS");
  if (dir && model.has_filename() && !model.has_parent_path() &&
      fs::is_regular_file(fs::path(dir) / model))
    return fs::path(dir) / model;
  throw InputError(model.string() + ": model file not found" +
                   (dir ? "" : " (a bare name is looked up in $SEMLOC_MODELS, which is not set)"));
}

}  // namespace semloc
