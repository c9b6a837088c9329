#include "semloc/semantic/detections.h"

#include <cmath>
#include <sstream>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc {

namespace {

// Box coordinates beyond these are refused (they would not fit a float box, and no image is
// that large): pixels in detections JSON, normalised units in YOLO labels.
constexpr double kMaxBoxCoordinate = 1e7;
constexpr double kMaxYoloCoordinate = 100;

}  // namespace

const std::vector<Detection>& DetectionSet::find(const std::string& key) const {
  static const std::vector<Detection> kEmpty;
  auto it = images.find(key);
  if (it != images.end()) return it->second;
  const std::string bare = std::filesystem::path(key).filename().string();
  it = images.find(bare);
  if (it != images.end()) return it->second;
  // A bare name asked of a file keyed by relative paths ("gray/1.png").
  for (const auto& [k, dets] : images)
    if (std::filesystem::path(k).filename() == bare) return dets;
  return kEmpty;
}

bool DetectionSet::contains(const std::string& key) const {
  if (images.count(key)) return true;
  const auto bare = std::filesystem::path(key).filename();
  for (const auto& [k, dets] : images)
    if (k == bare.string() || std::filesystem::path(k).filename() == bare) return true;
  return false;
}

DetectionSet loadDetections(const std::filesystem::path& path, const ClassSet* classes) {
  const std::string src = path.string();
  const auto j = nlohmann::json::parse(readFile(path), nullptr, false);
  if (j.is_discarded()) throw InputError(src + ": invalid JSON");
  if (!j.is_object()) throw InputError(src + ": expected a JSON object with \"images\"");
  DetectionSet out;
  if (classes) {
    out.classes = *classes;
  } else if (j.contains("classes")) {
    out.classes = ClassSet::fromJson(j["classes"], src);
  }
  if (j.contains("meta")) out.meta = j["meta"];
  if (!j.contains("images") || !j["images"].is_object())
    throw InputError(src + ": missing \"images\" object");
  for (const auto& [key, list] : j["images"].items()) {
    if (!list.is_array()) throw InputError(src + ": image '" + key + "': expected an array");
    auto& dets = out.images[key];
    for (size_t i = 0; i < list.size(); ++i) {
      const auto& e = list[i];
      const std::string where = src + ": image '" + key + "' entry " + std::to_string(i);
      if (!e.is_object()) throw InputError(where + ": expected an object");
      Detection d;
      std::string name;
      std::vector<double> box;
      double score = 1.0;
      try {
        name = e.at("class").get<std::string>();
        box = e.at("box").get<std::vector<double>>();
        if (e.contains("score")) {
          if (e["score"].is_null()) throw InputError("score is null (NaN?)");
          score = e["score"].get<double>();
        }
      } catch (const nlohmann::json::exception& ex) {
        throw InputError(where + ": " + ex.what());
      } catch (const InputError& ex) {
        throw InputError(where + ": " + ex.what());
      }
      const SemanticClass* c = out.classes.findByName(name);
      if (!c) throw InputError(where + ": unknown class '" + name + "'");
      if (box.size() != 4) throw InputError(where + ": box needs 4 numbers [x0,y0,x1,y1]");
      for (double v : box) {
        if (!std::isfinite(v)) throw InputError(where + ": box has a non-finite number");
        if (std::abs(v) > kMaxBoxCoordinate)
          throw InputError(where + ": box coordinate " + std::to_string(v) +
                           " beyond +-1e7 pixels");
      }
      if (!std::isfinite(score) || score < 0 || score > 1)
        throw InputError(where + ": score must be in [0, 1]");
      if (box[2] <= box[0] || box[3] <= box[1])
        throw InputError(where + ": empty box (x1 <= x0 or y1 <= y0)");
      d.class_id = c->id;
      d.score = static_cast<float>(score);
      d.box = cv::Rect2f(static_cast<float>(box[0]), static_cast<float>(box[1]),
                         static_cast<float>(box[2] - box[0]), static_cast<float>(box[3] - box[1]));
      dets.push_back(d);
    }
  }
  return out;
}

nlohmann::json detectionsToJson(const DetectionSet& detections) {
  nlohmann::json images = nlohmann::json::object();
  for (const auto& [key, dets] : detections.images) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& d : dets) {
      const SemanticClass* c = detections.classes.findById(d.class_id);
      if (!c) throw InputError("detections of '" + key + "': class id not in the class set");
      list.push_back({{"class", c->name},
                      {"score", d.score},
                      {"box", {d.box.x, d.box.y, d.box.x + d.box.width, d.box.y + d.box.height}}});
    }
    images[key] = std::move(list);
  }
  return {{"classes", detections.classes.toJson()}, {"meta", detections.meta}, {"images", images}};
}

void saveDetections(const std::filesystem::path& path, const DetectionSet& detections) {
  writeFileAtomic(path, detectionsToJson(detections).dump(1) + "\n");
}

std::vector<Detection> clipDetections(const std::vector<Detection>& detections, cv::Size size,
                                      const std::string& image_key) {
  std::vector<Detection> out;
  out.reserve(detections.size());
  const cv::Rect2f image(0, 0, static_cast<float>(size.width), static_cast<float>(size.height));
  for (size_t i = 0; i < detections.size(); ++i) {
    Detection d = detections[i];
    d.box = d.box & image;
    if (d.box.width <= 0 || d.box.height <= 0)
      throw InputError("image '" + image_key + "' detection " + std::to_string(i) +
                       ": box lies wholly outside the " + std::to_string(size.width) + "x" +
                       std::to_string(size.height) + " image");
    out.push_back(d);
  }
  return out;
}

std::vector<Detection> readYoloLabels(const std::filesystem::path& path, cv::Size size,
                                      const ClassSet& classes) {
  std::istringstream in(readFile(path));
  std::string line;
  std::vector<Detection> out;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream ls(line);
    std::vector<double> v;
    std::string tok;
    while (ls >> tok) {
      try {
        size_t pos = 0;
        v.push_back(std::stod(tok, &pos));
        if (pos != tok.size()) throw std::invalid_argument(tok);
      } catch (const std::exception&) {
        throw InputError(path.string() + ":" + std::to_string(number) + ": not a number '" + tok +
                         "'");
      }
    }
    if (v.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    if (v.size() != 5 && v.size() != 6)
      throw InputError(where + ": expected 'class cx cy w h [score]'");
    for (double x : v)
      if (!std::isfinite(x)) throw InputError(where + ": non-finite number");
    if (v[0] < 0 || v[0] > kMaxClassId || v[0] != std::floor(v[0]) ||
        !classes.findById(static_cast<int>(v[0])))
      throw InputError(where + ": unknown class id " + std::to_string(v[0]));
    const int id = static_cast<int>(v[0]);
    for (int k = 1; k <= 4; ++k)
      if (std::abs(v[k]) > kMaxYoloCoordinate)
        throw InputError(where + ": box coordinate " + std::to_string(v[k]) +
                         " far outside the image (normalised coordinates lie in [0, 1])");
    if (v[3] <= 0 || v[4] <= 0) throw InputError(where + ": empty box");
    if (v.size() == 6 && (v[5] < 0 || v[5] > 1))
      throw InputError(where + ": score must be in [0, 1]");
    Detection d;
    d.class_id = id;
    d.score = v.size() == 6 ? static_cast<float>(v[5]) : 1.0f;
    const double w = v[3] * size.width, h = v[4] * size.height;
    d.box = cv::Rect2f(static_cast<float>(v[1] * size.width - w / 2),
                       static_cast<float>(v[2] * size.height - h / 2), static_cast<float>(w),
                       static_cast<float>(h));
    out.push_back(d);
  }
  return out;
}

}  // namespace semloc
