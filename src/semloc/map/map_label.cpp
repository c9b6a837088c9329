#include "semloc/map/map_label.h"

#include "semloc/map/landmark_labels.h"
#include "semloc/semantic/labels.h"
#include "semloc/util/error.h"

namespace semloc {

nlohmann::json MapLabelStats::toJson() const {
  return {{"frames", frames},       {"frames_with_detections", frames_with_detections},
          {"keypoints", keypoints}, {"labelled_keypoints", labelled_keypoints},
          {"landmarks", landmarks}, {"labelled_landmarks", labelled_landmarks}};
}

MapLabelStats labelMap(SparseMap& map, const DetectionSet& detections, const std::string& source) {
  const cv::Size size(map.camera.width, map.camera.height);
  std::vector<std::vector<LabelSet>> labels(map.frames.size());
  MapLabelStats st;
  st.frames = map.frames.size();
  for (size_t fi = 0; fi < map.frames.size(); ++fi) {
    const MapFrame& f = map.frames[fi];
    if (!detections.contains(f.name)) {
      labels[fi].assign(f.size(), 0);
      continue;
    }
    ++st.frames_with_detections;
    std::vector<Detection> boxes;
    try {
      boxes = clipDetections(detections.find(f.name), size, f.name);
    } catch (const InputError& e) {
      throw InputError(source + ": " + e.what());
    }
    labels[fi] = labelKeypoints(f.keypoints, boxes);
  }
  // Only now change the map, so that an error leaves it as it was.
  map.classes = detections.classes;
  for (size_t fi = 0; fi < map.frames.size(); ++fi) {
    map.frames[fi].labels = std::move(labels[fi]);
    st.keypoints += map.frames[fi].size();
    for (LabelSet s : map.frames[fi].labels) st.labelled_keypoints += s != 0;
  }
  labelLandmarks(map.frames, map.landmarks);
  st.landmarks = map.landmarks.size();
  for (const auto& l : map.landmarks) st.labelled_landmarks += l.class_id >= 0;
  map.build["labels"] = {{"detections_source", source}, {"stats", st.toJson()}};
  map.validate(source);
  return st;
}

}  // namespace semloc
