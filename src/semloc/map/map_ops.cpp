#include "semloc/map/map_ops.h"

#include <sstream>
#include <utility>

#include "semloc/map/map_file.h"

namespace semloc {

namespace {

// The kept classes in the build log: the 64-bit mask as before for ids < 64, else the ids.
nlohmann::json classMaskJson(const LabelSet& m) {
  if (m.words() == 1) return m.low();
  return m.ids();
}

}  // namespace

MapFrame frameSubset(const MapFrame& frame, const std::vector<int>& rows) {
  MapFrame out;
  out.name = frame.name;
  out.timestamp_ns = frame.timestamp_ns;
  out.T_world_cam = frame.T_world_cam;
  if (!rows.empty())
    out.descriptors.create(static_cast<int>(rows.size()), frame.descriptors.cols,
                           frame.descriptors.type());
  for (size_t r = 0; r < rows.size(); ++r) {
    const int i = rows[r];
    out.keypoints.push_back(frame.keypoints[i]);
    out.labels.push_back(frame.labels[i]);
    out.landmark.push_back(frame.landmark[i]);
    frame.descriptors.row(i).copyTo(out.descriptors.row(static_cast<int>(r)));
  }
  return out;
}

SparseMap pruneMap(const SparseMap& map, const LabelSet& class_mask, const std::string& keep_name) {
  SparseMap out;
  out.camera = map.camera;
  out.extractor = map.extractor;
  out.descriptor_norm = map.descriptor_norm;
  out.classes = map.classes;
  out.vocabulary = map.vocabulary;
  out.keep = keep_name;
  out.build = map.build;
  // Landmarks kept: class in the mask.
  std::vector<int> lm_new(map.landmarks.size(), -1);
  // Keypoint remapping per frame.
  std::vector<std::vector<int>> kp_new(map.frames.size());
  for (size_t fi = 0; fi < map.frames.size(); ++fi) {
    const auto& f = map.frames[fi];
    auto& remap = kp_new[fi];
    remap.assign(f.size(), -1);
    int next = 0;
    for (size_t i = 0; i < f.size(); ++i)
      if (f.labels[i].intersects(class_mask)) remap[i] = next++;
  }
  for (size_t li = 0; li < map.landmarks.size(); ++li) {
    const auto& l = map.landmarks[li];
    if (l.class_id < 0 || !class_mask.has(l.class_id)) continue;
    Landmark nl = l;
    nl.observations.clear();
    for (const auto& o : l.observations)
      if (kp_new[o.frame][o.keypoint] >= 0)
        nl.observations.push_back({o.frame, kp_new[o.frame][o.keypoint]});
    if (nl.observations.size() < 2) continue;
    lm_new[li] = static_cast<int>(out.landmarks.size());
    out.landmarks.push_back(std::move(nl));
  }
  for (size_t fi = 0; fi < map.frames.size(); ++fi) {
    std::vector<int> rows;
    for (size_t i = 0; i < kp_new[fi].size(); ++i)
      if (kp_new[fi][i] >= 0) rows.push_back(static_cast<int>(i));
    MapFrame nf = frameSubset(map.frames[fi], rows);
    for (int& l : nf.landmark) l = l >= 0 ? lm_new[l] : -1;
    out.frames.push_back(std::move(nf));
  }
  // Observations of dropped landmarks were unlinked above; links of kept landmarks whose
  // observation was dropped are impossible (an observation is dropped only with its keypoint).
  out.rebuildDatabase();
  out.build["pruned"] = {{"keep", keep_name}, {"class_mask", classMaskJson(class_mask)}};
  out.validate("pruned map");
  return out;
}

nlohmann::json mapInfo(const SparseMap& map) {
  nlohmann::json j;
  size_t keypoints = 0, labelled = 0;
  for (const auto& f : map.frames) {
    keypoints += f.size();
    for (auto l : f.labels) labelled += l != 0;
  }
  j["frames"] = map.frames.size();
  j["keypoints"] = keypoints;
  j["labelled_keypoints"] = labelled;
  j["landmarks"] = map.landmarks.size();
  j["observations"] = map.numObservations();
  j["keep"] = map.keep;
  j["extractor"] = map.extractor.toJson();
  j["camera"] = cameraToJson(map.camera);
  j["vocabulary"] = {{"words", map.vocabulary.numWords()},
                     {"nodes", map.vocabulary.numNodes()},
                     {"branching", map.vocabulary.branching()},
                     {"depth", map.vocabulary.depth()}};
  nlohmann::json per_class = nlohmann::json::object();
  for (const auto& [id, n] : map.landmarksPerClass()) {
    const auto* c = map.classes.findById(id);
    per_class[id < 0 ? "none" : (c ? c->name : std::to_string(id))] = n;
  }
  j["landmarks_per_class"] = per_class;
  j["bytes"] = mapSectionBytes(map).toJson();
  j["memory_bytes"] = map.memoryBytes();
  return j;
}

std::string mapInfoText(const SparseMap& map) {
  const auto j = mapInfo(map);
  std::ostringstream o;
  o << "frames        " << j["frames"] << "\n"
    << "keypoints     " << j["keypoints"] << " (" << j["labelled_keypoints"] << " labelled)\n"
    << "landmarks     " << j["landmarks"] << "\n"
    << "observations  " << j["observations"] << "\n"
    << "keep          " << map.keep << "\n"
    << "extractor     " << map.extractor.toJson().dump() << "\n"
    << "camera        " << cameraModelName(map.camera.model) << " " << map.camera.width << "x"
    << map.camera.height << "\n"
    << "vocabulary    " << map.vocabulary.numWords() << " words (branching "
    << map.vocabulary.branching() << ", depth " << map.vocabulary.depth() << ")\n"
    << "landmarks per class:\n";
  for (const auto& [name, n] : j["landmarks_per_class"].items())
    o << "  " << name << " " << n << "\n";
  o << "bytes per section:\n";
  for (const auto& [name, n] : j["bytes"].items()) o << "  " << name << " " << n << "\n";
  o << "memory (in RAM, approx.) " << j["memory_bytes"] << " bytes\n";
  return o.str();
}

}  // namespace semloc
